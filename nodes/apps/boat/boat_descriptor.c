/* The boat app for the host, emulator and board mains (core/co_app.h): three accelerometer codes, impeller
 * pulses. */
#include <stddef.h>

#include "boat_app.h"
#include "co_app.h"

typedef struct slot {
    boat_app app;
    co_app_source source;
} slot;

static int read_inputs(void *context, int32_t acc_codes[3], int32_t *pulses)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (co_app_source_read(&self->source, values, 4) == 0) {
        return BOAT_INPUT_ABSENT;
    }
    acc_codes[0] = values[0];
    acc_codes[1] = values[1];
    acc_codes[2] = values[2];
    *pulses = values[3];
    return BOAT_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    boat_inputs inputs = {.context = self, .read = read_inputs};
    return boat_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_SLOTS(slot, start)

static const co_app_counter counters[] = {
    {"without reading", offsetof(boat_app, err.sensor_absent)},
    {"accelerometer faults", offsetof(boat_app, err.accel_fault)},
    {"impeller stopped", offsetof(boat_app, err.impeller_stopped)},
    {"suspected missing pulses", offsetof(boat_app, err.pulse_missing)},
    {NULL, 0},
};

const co_app co_app_boat = {
    OD_BOAT_APP_FIELDS,
    .required = 4,
    .stimulus_help = CO_APP_HELP(
        "  --stimulus FILE   stimulus: '#' comments, a header with columns 'acc_x', 'acc_y', 'acc_z',\n"
        "                    'impeller_pulses',\n"
        "                    then one record per SYNC received while OPERATIONAL\n"
        "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"),
    .counters = counters,
    .init = init,
    .node = node,
};
