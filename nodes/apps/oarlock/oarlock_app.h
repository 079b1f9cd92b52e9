/*
 * ORAC oarlock force node application (portable: no port, no vendor header).
 *
 * On every SYNC while OPERATIONAL it reads the bridge ADC codes (and the
 * optional sweep potentiometer) through the app's input hooks, runs the
 * signal chain of oarlock_channel.h and writes 0x2000:
 *   sub1 SYNC counter; sub2 status flags (oarlock.toml [flags.oarlock_status]);
 *   sub3 pin force, 0.1 N (0 and flagged when not a measurement);
 *   sub4 sweep angle, 0.01 deg; sub5 last raw bridge code; sub6 tare state
 *   (0 idle, 1 running, 2 done, 3 refused: loaded, 4 refused: sensor
 *   missing/saturated, 5 refused: settings).
 * Calibration 0x2100 and conditioning 0x2101 are applied each time the node
 * enters OPERATIONAL (SDO writes while OPERATIONAL take effect at the next
 * start); a refused set flags every sample not_calibrated.
 *
 * Tare (thesis 2.5) is an SDO command: writing 1 to 0x2102:1 starts a window
 * of 0x2102:2 samples at the next SYNC (the command reads back 0 once taken);
 * when the window completes unloaded, the mean bridge voltage becomes C0, is
 * written to 0x2100:1 (so 0x1010 stores it) and the change to 0x2102:5. A
 * window during which the force, read with the present calibration, leaves
 * ±0x2102:3 or moves more than 0x2102:4 peak to peak is refused: C0 is kept,
 * the sample flags tare_refused and the tare state says why.
 *
 * EMCY (co_node_emcy_raise/clear, conditions CO_EMCY_APPLICATION + n): each
 * condition below is raised on its first sample with code 0xFF01 + n and
 * cleared with the first sample without it; the status flags say the same
 * per sample. A tare refusal stays raised until a tare succeeds.
 */
#ifndef ORAC_OARLOCK_APP_H
#define ORAC_OARLOCK_APP_H

#include "co_app.h"
#include "oarlock_channel.h"
#include "od_oarlock.h"

/* What the input hooks return (core/co_app.h). */
#define OARLOCK_INPUT_OK CO_APP_INPUT_OK
#define OARLOCK_INPUT_ABSENT CO_APP_INPUT_ABSENT

typedef struct oarlock_inputs {
    void *context;
    /* Bridge ADC codes taken since the previous SYNC into codes[0..capacity), count in *count.
     * NULL = no bridge. */
    int (*read_bridge)(void *context, int32_t *codes, uint32_t capacity, uint32_t *count);
    /* Sweep potentiometer code latched at this SYNC. NULL = no potentiometer. */
    int (*read_sweep)(void *context, int32_t *code);
} oarlock_inputs;

/* Conditions reported by EMCY, code OARLOCK_EMCY_CODE_BASE + condition (manufacturer specific). */
#define OARLOCK_EMCY_CODE_BASE 0xFF01u
enum oarlock_condition {
    OARLOCK_CONDITION_SATURATED = 0,     /* bridge at an ADC rail: disconnected or overloaded */
    OARLOCK_CONDITION_OUT_OF_RANGE = 1,  /* no root / outside the force range */
    OARLOCK_CONDITION_TARE_REFUSED = 2,  /* tare refused: oar loaded, sensor fault or settings */
    OARLOCK_CONDITION_NOT_CALIBRATED = 3 /* calibration or settings refused at start */
};
#define OARLOCK_CONDITIONS 4

typedef struct oarlock_app_errors {
    uint32_t sensor_absent; /* samples without a bridge reading */
    uint32_t saturated;     /* samples with a code at a rail */
    uint32_t out_of_range;  /* samples with no valid force */
    uint32_t tare_refused;  /* tare commands refused */
    uint32_t tare_done;     /* tares that replaced C0 */
    uint32_t configuration; /* starts whose settings were refused */
    uint32_t clipped;       /* values that did not fit their PDO field */
} oarlock_app_errors;

typedef struct oarlock_app {
    co_node node;
    oarlock_channel channel;
    oarlock_inputs inputs;
    uint16_t conditions; /* raised EMCY conditions, one bit each (co_app_condition) */
    oarlock_output last; /* the last sample, for diagnostics */
    oarlock_app_errors err;
} oarlock_app;

/* The descriptor (core/co_app.h) of this kind for the host, emulator and board mains. */
extern const co_app co_app_oarlock;

/* Initialise the node on the generated oarlock dictionary (sends boot-up). As seat_app_init. */
int oarlock_app_init(oarlock_app *app, const co_port *port, const oarlock_inputs *inputs, uint8_t node_id);

/* The settings the dictionary holds now (0x2100-0x2102), as the channel takes them. */
void oarlock_app_settings(oarlock_settings *settings);

#endif /* ORAC_OARLOCK_APP_H */
