/* The heart-rate app for the host, emulator and board mains (core/co_app.h): beat count, age of the last
 * beat. */
#include <stddef.h>

#include "co_app.h"
#include "hr_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   stimulus: '#' comments, a header with columns 'beat_count', 'last_beat_age_us',\n"            \
    "                    then one record per SYNC received while OPERATIONAL\n"                                        \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

typedef CO_APP_SLOT(hr_app) slot;

static int read_inputs(void *context, int32_t *beat_count, int32_t *last_beat_age_us)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (co_app_source_read(&self->source, values, 2) == 0) {
        return HR_INPUT_ABSENT;
    }
    *beat_count = values[0];
    *last_beat_age_us = values[1];
    return HR_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    hr_inputs inputs = {.context = self, .read = read_inputs};
    return hr_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_DESCRIPTOR(co_app_hr, OD_HR_APP_FIELDS, 2, slot, start, hr_app, "samples without reading||", STIMULUS_HELP);
