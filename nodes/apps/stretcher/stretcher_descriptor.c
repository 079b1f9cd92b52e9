/* The stretcher app for the host, emulator and board mains (core/co_app.h): six bridge channels. */
#include <stddef.h>
#include <string.h>

#include "co_app.h"
#include "stretcher_app.h"

typedef struct slot {
    stretcher_app app;
    co_app_source source;
} slot;

static int read_channels(void *context, int32_t codes[SL_CHANNELS])
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (co_app_source_read(&self->source, values, SL_CHANNELS) == 0) {
        return STRETCHER_INPUT_ABSENT;
    }
    memcpy(codes, values, sizeof(int32_t) * SL_CHANNELS);
    return STRETCHER_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    stretcher_inputs inputs = {.context = self, .read_channels = read_channels};
    return stretcher_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_SLOTS(slot, start)

static const co_app_counter counters[] = {
    {"without reading", offsetof(stretcher_app, err.sensor_absent)},
    {"saturated", offsetof(stretcher_app, err.saturated)},
    {"out of range", offsetof(stretcher_app, err.out_of_range)},
    {"starts without calibration", offsetof(stretcher_app, err.configuration)},
    {NULL, 0},
};

const co_app co_app_stretcher = {
    OD_STRETCHER_APP_FIELDS,
    .required = SL_CHANNELS,
    .stimulus_help = CO_APP_HELP(
        "  --stimulus FILE   plate stimulus: '#' comments, a header with columns 'ch1' .. 'ch6',\n"
        "                    then one record per SYNC received while OPERATIONAL\n"
        "  --nv FILE         non-volatile storage file (store/restore)\n"),
    .counters = counters,
    .init = init,
    .node = node,
};
