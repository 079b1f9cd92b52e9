/* The oarangle app for the host, emulator and board mains (core/co_app.h): 12 cluster axes, optional second
 * loom accelerometer (3 axes). */
#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "co_app.h"
#include "oarangle_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   cluster stimulus: '#' comments, a header with the columns oar_mag_x..z,\n"                    \
    "                    oar_acc_x..z, rig_mag_x..z, rig_acc_x..z (raw codes) and, for a second\n"                     \
    "                    loom accelerometer (eq. 4.87), oar_acc2_x..z,\n"                                              \
    "                    then one record per SYNC received while OPERATIONAL\n"                                        \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

#define SECOND_AXES 3

typedef struct slot {
    oarangle_app app;
    co_app_source source;
    int32_t second[SECOND_AXES]; /* the second accelerometer's codes of the record just read */
    bool second_fresh;
} slot;

static int read_axes(void *context, int32_t codes[OARANGLE_AXES])
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    int count = co_app_source_read(&self->source, values, OARANGLE_AXES);
    self->second_fresh = count >= OARANGLE_AXES + SECOND_AXES;
    if (count == 0) {
        return OARANGLE_INPUT_ABSENT;
    }
    memcpy(codes, values, sizeof(int32_t) * OARANGLE_AXES);
    if (self->second_fresh) {
        memcpy(self->second, &values[OARANGLE_AXES], sizeof self->second);
    }
    return OARANGLE_INPUT_OK;
}

static int read_second_accelerometer(void *context, int32_t codes[3])
{
    const slot *self = context;
    if (!self->second_fresh) {
        return OARANGLE_INPUT_ABSENT;
    }
    memcpy(codes, self->second, sizeof self->second);
    return OARANGLE_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    oarangle_inputs inputs = {
        .context = self, .read_axes = read_axes, .read_second_accelerometer = read_second_accelerometer};
    return oarangle_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_DESCRIPTOR(co_app_oarangle, OD_OARANGLE_APP_FIELDS, OARANGLE_AXES, slot, start, oarangle_app,
                  "samples without reading||||", STIMULUS_HELP);
