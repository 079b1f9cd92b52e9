/* The boat app for the emulator and board mains (core/co_app.h): three accelerometer codes, impeller pulses. */
#include "boat_app.h"
#include "co_app.h"

static boat_app app;
static co_app_source source;

static int read_inputs(void *context, int32_t acc_codes[3], int32_t *pulses)
{
    (void)context;
    int32_t values[CO_APP_VALUES_MAX];
    if (source.next(source.context, values) < 4) {
        return BOAT_INPUT_ABSENT;
    }
    acc_codes[0] = values[0];
    acc_codes[1] = values[1];
    acc_codes[2] = values[2];
    *pulses = values[3];
    return BOAT_INPUT_OK;
}

static int init(const co_port *port, const co_app_source *input, uint8_t node_id)
{
    source = *input;
    boat_inputs inputs = {.context = NULL, .read = read_inputs};
    return boat_app_init(&app, port, &inputs, node_id);
}

static co_node *node(void) { return &app.node; }

static const char *const columns[] = {OD_BOAT_STIMULUS_COLUMN_ACC_X, OD_BOAT_STIMULUS_COLUMN_ACC_Y,
                                      OD_BOAT_STIMULUS_COLUMN_ACC_Z, OD_BOAT_STIMULUS_COLUMN_IMPELLER_PULSES};

const co_app co_app_boat = {.kind = "boat", .default_node_id = OD_BOAT_DEFAULT_NODE_ID, .columns = columns,
                            .required = 4, .count = 4, .init = init, .node = node};
