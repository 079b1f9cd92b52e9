/* The oarangle app for the emulator and board mains (core/co_app.h): 12 cluster axes, optional second
 * loom accelerometer (3 axes). */
#include <string.h>

#include "co_app.h"
#include "oarangle_app.h"

#define SECOND_AXES 3

typedef struct slot {
    oarangle_app app;
    co_app_source source;
    int32_t second[SECOND_AXES];
    int second_fresh;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_axes(void *context, int32_t codes[OARANGLE_AXES])
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    int count = self->source.next(self->source.context, values);
    self->second_fresh = 0;
    if (count < OARANGLE_AXES) {
        return OARANGLE_INPUT_ABSENT;
    }
    memcpy(codes, values, sizeof(int32_t) * OARANGLE_AXES);
    if (count >= OARANGLE_AXES + SECOND_AXES) {
        memcpy(self->second, &values[OARANGLE_AXES], sizeof self->second);
        self->second_fresh = 1;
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

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    oarangle_inputs inputs = {.context = self, .read_axes = read_axes,
                              .read_second_accelerometer = read_second_accelerometer};
    return oarangle_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[OARANGLE_AXES + SECOND_AXES] = {
    OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_X, OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_Y,
    OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_Z, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_X,
    OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_Y, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_Z,
    OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_X, OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_Y,
    OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_Z, OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_X,
    OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_Y, OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_Z,
    OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_X, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_Y,
    OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_Z};

const co_app co_app_oarangle = {.kind = "oarangle", .default_node_id = OD_OARANGLE_DEFAULT_NODE_ID,
                                .columns = columns, .required = OARANGLE_AXES,
                                .count = OARANGLE_AXES + SECOND_AXES, .init = init, .node = node};
