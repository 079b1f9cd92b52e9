/* The stretcher app for the emulator and board mains (core/co_app.h): six bridge channels. */
#include <string.h>

#include "co_app.h"
#include "stretcher_app.h"

typedef struct slot {
    stretcher_app app;
    co_app_source source;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_channels(void *context, int32_t codes[SL_CHANNELS])
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (self->source.next(self->source.context, values) < SL_CHANNELS) {
        return STRETCHER_INPUT_ABSENT;
    }
    memcpy(codes, values, sizeof(int32_t) * SL_CHANNELS);
    return STRETCHER_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    stretcher_inputs inputs = {.context = self, .read_channels = read_channels};
    return stretcher_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[SL_CHANNELS] = {
    OD_STRETCHER_STIMULUS_COLUMN_CH1, OD_STRETCHER_STIMULUS_COLUMN_CH2, OD_STRETCHER_STIMULUS_COLUMN_CH3,
    OD_STRETCHER_STIMULUS_COLUMN_CH4, OD_STRETCHER_STIMULUS_COLUMN_CH5, OD_STRETCHER_STIMULUS_COLUMN_CH6};

const co_app co_app_stretcher = {.kind = "stretcher", .default_node_id = OD_STRETCHER_DEFAULT_NODE_ID,
                                 .columns = columns, .required = SL_CHANNELS, .count = SL_CHANNELS,
                                 .init = init, .node = node};
