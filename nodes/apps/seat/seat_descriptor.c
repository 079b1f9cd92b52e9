/* The seat app for the emulator and board mains (core/co_app.h). */
#include "co_app.h"
#include "seat_app.h"

static seat_app app;
static co_app_source source;

static int read_encoder(void *context, int32_t *counts)
{
    (void)context;
    int32_t values[CO_APP_VALUES_MAX];
    if (source.next(source.context, values) < 1) {
        return SEAT_INPUT_ABSENT;
    }
    *counts = values[0];
    return SEAT_INPUT_OK;
}

static int init(const co_port *port, const co_app_source *input, uint8_t node_id)
{
    source = *input;
    seat_inputs inputs = {.context = NULL, .read_encoder = read_encoder};
    return seat_app_init(&app, port, &inputs, node_id);
}

static co_node *node(void) { return &app.node; }

static const char *const columns[] = {OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS};

const co_app co_app_seat = {.kind = "seat", .default_node_id = OD_SEAT_DEFAULT_NODE_ID, .columns = columns,
                            .required = 1, .count = 1, .init = init, .node = node};
