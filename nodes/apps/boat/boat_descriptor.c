/* The boat app for the emulator and board mains (core/co_app.h): three accelerometer codes, impeller pulses. */
#include "boat_app.h"
#include "co_app.h"

typedef struct slot {
    boat_app app;
    co_app_source source;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_inputs(void *context, int32_t acc_codes[3], int32_t *pulses)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (self->source.next(self->source.context, values) < 4) {
        return BOAT_INPUT_ABSENT;
    }
    acc_codes[0] = values[0];
    acc_codes[1] = values[1];
    acc_codes[2] = values[2];
    *pulses = values[3];
    return BOAT_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    boat_inputs inputs = {.context = self, .read = read_inputs};
    return boat_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[] = {OD_BOAT_STIMULUS_COLUMN_ACC_X, OD_BOAT_STIMULUS_COLUMN_ACC_Y,
                                      OD_BOAT_STIMULUS_COLUMN_ACC_Z, OD_BOAT_STIMULUS_COLUMN_IMPELLER_PULSES};

const co_app co_app_boat = {.kind = "boat", .default_node_id = OD_BOAT_DEFAULT_NODE_ID, .columns = columns,
                            .required = 4, .count = 4, .init = init, .node = node};
