/* The boat app for the host, emulator and board mains (core/co_app.h): three accelerometer codes, impeller
 * pulses. */
#include <stddef.h>

#include "boat_app.h"
#include "co_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   stimulus: '#' comments, a header with columns 'acc_x', 'acc_y', 'acc_z',\n"                   \
    "                    'impeller_pulses',\n"                                                                         \
    "                    then one record per SYNC received while OPERATIONAL\n"                                        \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

typedef CO_APP_SLOT(boat_app) slot;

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

CO_APP_DESCRIPTOR(co_app_boat, OD_BOAT_APP_FIELDS, 4, slot, start, boat_app,
                  "without reading||accelerometer faults|impeller stopped|suspected missing pulses|", STIMULUS_HELP);
