/*
 * ORAC boat node application (portable: no port, no vendor header).
 *
 * On every SYNC while OPERATIONAL it reads the accelerometer's three codes and
 * the impeller's cumulative pulse count through the input hook, conditions
 * them (core/estimators/boat_conditioning.h: surge acceleration with the
 * static tilt removed, distance = c × pulses, eq. 5.33, fault and
 * missing-pulse detection) and writes 0x2000:
 *   sub1 SYNC counter
 *   sub2 status (boat.toml [flags.boat_status]): sensor_absent, accel_fault,
 *        impeller_stopped, pulse_missing, saturated, tilt_settling
 *   sub3 surge acceleration 1 mm/s², sub4 distance 1 mm, sub5 raw pulses,
 *   sub6 tilt 1e-4 rad, sub7..9 raw accelerometer codes
 * The configuration 0x2100 is applied (and the conditioning reset) each time
 * the node enters OPERATIONAL.
 */
#ifndef ORAC_BOAT_APP_H
#define ORAC_BOAT_APP_H

#include "co_app.h"
#include "estimators/boat_conditioning.h"
#include "od_boat.h"

/* What the input hooks return (core/co_app.h). */
#define BOAT_INPUT_OK CO_APP_INPUT_OK
#define BOAT_INPUT_ABSENT CO_APP_INPUT_ABSENT

typedef struct boat_inputs {
    void *context;
    /* Read the accelerometer codes (x, y, z) and cumulative impeller pulses latched at this SYNC. */
    int (*read)(void *context, int32_t acc_codes[3], int32_t *pulses);
} boat_inputs;

typedef struct boat_app_errors {
    uint32_t sensor_absent;
    uint32_t configuration; /* starts whose 0x2100 settings were refused */
    uint32_t accel_fault;
    uint32_t impeller_stopped;
    uint32_t pulse_missing;
    uint32_t saturated;
} boat_app_errors;

typedef struct boat_app {
    co_node node;
    bc_state conditioning;
    boat_inputs inputs;
    boat_app_errors err;
} boat_app;

/* The descriptor (core/co_app.h) of this kind for the host, emulator and board mains. */
extern const co_app co_app_boat;

/* Initialise the CANopen node on the generated boat dictionary (sends boot-up).
 * CO_ERR_ARGUMENT on NULL / bad node id. Memory: sizeof(boat_app), no heap. */
int boat_app_init(boat_app *app, const co_port *port, const boat_inputs *inputs, uint8_t node_id);

#endif /* ORAC_BOAT_APP_H */
