/* The seat app for the emulator and board mains (core/co_app.h): the encoder count, optionally the node's
 * microsecond counter latched at that SYNC (the simulator's sync_latch_us; a board's source gives none). */
#include <stdbool.h>

#include "co_app.h"
#include "seat_app.h"

typedef struct slot {
    seat_app app;
    co_app_source source;
    int32_t latch_us;
    bool have_latch;
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_encoder(void *context, int32_t *counts)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    int count = self->source.next(self->source.context, values);
    self->have_latch = false;
    if (count < 1) {
        return SEAT_INPUT_ABSENT;
    }
    *counts = values[0];
    if (count >= 2) {
        self->latch_us = values[1];
        self->have_latch = true;
    }
    return SEAT_INPUT_OK;
}

static int read_latch(void *context, co_time_us rx_time_us, uint32_t *latch_us)
{
    const slot *self = context;
    (void)rx_time_us;
    if (!self->have_latch) {
        return SEAT_INPUT_ABSENT;
    }
    *latch_us = (uint32_t)self->latch_us;
    return SEAT_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    seat_inputs inputs = {.context = self, .read_encoder = read_encoder, .read_latch = read_latch};
    return seat_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[] = {OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS, OD_SEAT_STIMULUS_COLUMN_SYNC_LATCH_US};

const co_app co_app_seat = {.kind = "seat", .default_node_id = OD_SEAT_DEFAULT_NODE_ID, .columns = columns,
                            .required = 1, .count = 2, .init = init, .node = node};
