/*
 * ORAC stretcher (foot plate) force node application (portable).
 *
 * On every SYNC while OPERATIONAL it reads the six half-bridge codes through
 * the input hook, runs stretcher_channel.h and writes 0x2000: SYNC counter,
 * status (stretcher.toml [flags.stretcher_status]), normal force and shear
 * (0.1 N), centre of force x, y (0.01 mm; 0 and flagged cof_undefined while
 * |F| <= 0x2102:10) and the fit residual (0.01 mV rms). Coefficients
 * 0x2100 (push) / 0x2101 (pull), offsets and settings 0x2102 are applied,
 * and the pseudo-inverses prepared, each time the node enters OPERATIONAL.
 *
 * EMCY (co_node_emcy_raise/clear, condition CO_EMCY_APPLICATION + n, code
 * STRETCHER_EMCY_CODE_BASE + n): saturated channel, out of range, not
 * calibrated (singular matrix or refused settings; info = 1 push / 2 pull
 * set refused), raised on the first sample with the condition and cleared
 * on the first without.
 */
#ifndef ORAC_STRETCHER_APP_H
#define ORAC_STRETCHER_APP_H

#include "co_app.h"
#include "od_stretcher.h"
#include "stretcher_channel.h"

/* What the input hooks return (core/co_app.h). */
#define STRETCHER_INPUT_OK CO_APP_INPUT_OK
#define STRETCHER_INPUT_ABSENT CO_APP_INPUT_ABSENT

typedef struct stretcher_inputs {
    void *context;
    /* The six channel codes latched at this SYNC. NULL = no plate. */
    int (*read_channels)(void *context, int32_t codes[SL_CHANNELS]);
} stretcher_inputs;

#define STRETCHER_EMCY_CODE_BASE 0xFF11u
enum stretcher_condition {
    STRETCHER_CONDITION_SATURATED = 0,
    STRETCHER_CONDITION_OUT_OF_RANGE = 1,
    STRETCHER_CONDITION_NOT_CALIBRATED = 2
};
#define STRETCHER_CONDITIONS 3

typedef struct stretcher_app_errors {
    uint32_t sensor_absent;
    uint32_t saturated;
    uint32_t out_of_range;
    uint32_t configuration; /* starts with no usable coefficient set */
    uint32_t set_refused;   /* starts where one of the two sets was singular */
    uint32_t clipped;
} stretcher_app_errors;

typedef struct stretcher_app {
    co_node node;
    stretcher_channel channel;
    stretcher_inputs inputs;
    uint16_t conditions; /* raised EMCY conditions, one bit each (co_app_condition) */
    stretcher_output last;
    stretcher_app_errors err;
} stretcher_app;

/* The descriptor (core/co_app.h) of this kind for the host, emulator and board mains. */
extern const co_app co_app_stretcher;

int stretcher_app_init(stretcher_app *app, const co_port *port, const stretcher_inputs *inputs, uint8_t node_id);

/* The settings the dictionary holds now (0x2100-0x2102). */
void stretcher_app_settings(stretcher_settings *settings);

#endif /* ORAC_STRETCHER_APP_H */
