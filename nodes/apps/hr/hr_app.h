/*
 * ORAC heart-rate node application (portable: no port, no vendor header).
 *
 * On every SYNC while OPERATIONAL it reads the chest-strap receiver's
 * cumulative beat count and the age of its latest beat (µs) through the input
 * hook, runs the beat-interval estimator (core/estimators/heart_beat.h:
 * implausible intervals rejected) and writes 0x2000:
 *   sub1 SYNC counter
 *   sub2 status (hr.toml [flags.hr_status]): sensor_absent (no receiver, or
 *        no interval accepted yet), interval_rejected, new_beat, beat_timeout,
 *        saturated
 *   sub3 heart rate 0.01 /min, sub4 last accepted R-R interval 0.1 ms,
 *   sub5 beats accepted, sub6 beats rejected (both wrap at 65536)
 * The configuration 0x2100 is applied (and the estimator reset) each time the
 * node enters OPERATIONAL.
 */
#ifndef ORAC_HR_APP_H
#define ORAC_HR_APP_H

#include "co_app.h"
#include "estimators/heart_beat.h"
#include "od_hr.h"

/* What the input hooks return (core/co_app.h). */
#define HR_INPUT_OK CO_APP_INPUT_OK
#define HR_INPUT_ABSENT CO_APP_INPUT_ABSENT

typedef struct hr_inputs {
    void *context;
    /* Cumulative beat count and latest beat's age at this SYNC (µs, < 0 before the first beat). */
    int (*read)(void *context, int32_t *beat_count, int32_t *last_beat_age_us);
} hr_inputs;

typedef struct hr_app_errors {
    uint32_t sensor_absent;
    uint32_t configuration;
    uint32_t saturated;
} hr_app_errors;

typedef struct hr_app {
    co_node node;
    hb_state estimator;
    hr_inputs inputs;
    hr_app_errors err;
} hr_app;

/* The descriptor (core/co_app.h) of this kind for the host, emulator and board mains. */
extern const co_app co_app_hr;

/* Initialise the CANopen node on the generated hr dictionary (sends boot-up). */
int hr_app_init(hr_app *app, const co_port *port, const hr_inputs *inputs, uint8_t node_id);

#endif /* ORAC_HR_APP_H */
