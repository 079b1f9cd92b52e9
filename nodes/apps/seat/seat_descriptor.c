/* The seat app for the emulator and board mains (core/co_app.h). */
#include "co_app.h"
#include "seat_app.h"

typedef struct slot {
    seat_app app;
    co_app_source source;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_encoder(void *context, int32_t *counts)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    if (self->source.next(self->source.context, values) < 1) {
        return SEAT_INPUT_ABSENT;
    }
    *counts = values[0];
    return SEAT_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    seat_inputs inputs = {.context = self, .read_encoder = read_encoder};
    return seat_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[] = {OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS};

const co_app co_app_seat = {.kind = "seat", .default_node_id = OD_SEAT_DEFAULT_NODE_ID, .columns = columns,
                            .required = 1, .count = 1, .init = init, .node = node};
