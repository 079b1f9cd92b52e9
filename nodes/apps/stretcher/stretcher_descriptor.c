/* The stretcher app for the host, emulator and board mains (core/co_app.h): six bridge channels. */
#include <stddef.h>
#include <string.h>

#include "co_app.h"
#include "stretcher_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   plate stimulus: '#' comments, a header with columns 'ch1' .. 'ch6',\n"                        \
    "                    then one record per SYNC received while OPERATIONAL\n"                                        \
    "  --nv FILE         non-volatile storage file (store/restore)\n"

typedef CO_APP_SLOT(stretcher_app) slot;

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

CO_APP_DESCRIPTOR(co_app_stretcher, OD_STRETCHER_APP_FIELDS, SL_CHANNELS, slot, start, stretcher_app,
                  "without reading|saturated|out of range|starts without calibration||", STIMULUS_HELP);
