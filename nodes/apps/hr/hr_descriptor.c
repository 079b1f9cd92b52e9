/* The heart-rate app for the emulator and board mains (core/co_app.h): beat count, age of the last beat. */
#include "co_app.h"
#include "hr_app.h"

typedef struct slot {
    hr_app app;
    co_app_source source;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_inputs(void *context, int32_t *beat_count, int32_t *last_beat_age_us)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (self->source.next(self->source.context, values) < 2) {
        return HR_INPUT_ABSENT;
    }
    *beat_count = values[0];
    *last_beat_age_us = values[1];
    return HR_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    hr_inputs inputs = {.context = self, .read = read_inputs};
    return hr_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[] = {OD_HR_STIMULUS_COLUMN_BEAT_COUNT, OD_HR_STIMULUS_COLUMN_LAST_BEAT_AGE_US};

const co_app co_app_hr = {.kind = "hr", .default_node_id = OD_HR_DEFAULT_NODE_ID, .columns = columns,
                          .required = 2, .count = 2, .init = init, .node = node};
