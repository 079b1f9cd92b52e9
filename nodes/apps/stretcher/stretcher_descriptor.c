/* The stretcher app for the emulator and board mains (core/co_app.h): six bridge channels. */
#include <string.h>

#include "co_app.h"
#include "stretcher_app.h"

static stretcher_app app;
static co_app_source source;

static int read_channels(void *context, int32_t codes[SL_CHANNELS])
{
    (void)context;
    int32_t values[CO_APP_VALUES_MAX];
    if (source.next(source.context, values) < SL_CHANNELS) {
        return STRETCHER_INPUT_ABSENT;
    }
    memcpy(codes, values, sizeof(int32_t) * SL_CHANNELS);
    return STRETCHER_INPUT_OK;
}

static int init(const co_port *port, const co_app_source *input, uint8_t node_id)
{
    source = *input;
    stretcher_inputs inputs = {.context = NULL, .read_channels = read_channels};
    return stretcher_app_init(&app, port, &inputs, node_id);
}

static co_node *node(void) { return &app.node; }

static const char *const columns[SL_CHANNELS] = {
    OD_STRETCHER_STIMULUS_COLUMN_CH1, OD_STRETCHER_STIMULUS_COLUMN_CH2, OD_STRETCHER_STIMULUS_COLUMN_CH3,
    OD_STRETCHER_STIMULUS_COLUMN_CH4, OD_STRETCHER_STIMULUS_COLUMN_CH5, OD_STRETCHER_STIMULUS_COLUMN_CH6};

const co_app co_app_stretcher = {.kind = "stretcher", .default_node_id = OD_STRETCHER_DEFAULT_NODE_ID,
                                 .columns = columns, .required = SL_CHANNELS, .count = SL_CHANNELS,
                                 .init = init, .node = node};
