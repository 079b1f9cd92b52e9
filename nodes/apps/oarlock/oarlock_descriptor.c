/* The oarlock app for the emulator and board mains (core/co_app.h): bridge code, optional sweep code. */
#include "co_app.h"
#include "oarlock_app.h"

static oarlock_app app;
static co_app_source source;
static int32_t record[CO_APP_VALUES_MAX];
static int record_count; /* values of this SYNC's record (read_bridge reads, read_sweep follows) */

static int read_bridge(void *context, int32_t *codes, uint32_t capacity, uint32_t *count)
{
    (void)context;
    *count = 0;
    record_count = (capacity < 1u) ? 0 : source.next(source.context, record);
    if (record_count < 1) {
        record_count = 0;
        return OARLOCK_INPUT_ABSENT;
    }
    codes[0] = record[0];
    *count = 1;
    return OARLOCK_INPUT_OK;
}

static int read_sweep(void *context, int32_t *code)
{
    (void)context;
    if (record_count < 2) {
        return OARLOCK_INPUT_ABSENT;
    }
    *code = record[1];
    return OARLOCK_INPUT_OK;
}

static int init(const co_port *port, const co_app_source *input, uint8_t node_id)
{
    source = *input;
    oarlock_inputs inputs = {.context = NULL, .read_bridge = read_bridge, .read_sweep = read_sweep};
    return oarlock_app_init(&app, port, &inputs, node_id);
}

static co_node *node(void) { return &app.node; }

static const char *const columns[] = {OD_OARLOCK_STIMULUS_COLUMN_BRIDGE_CODE, OD_OARLOCK_STIMULUS_COLUMN_SWEEP_CODE};

const co_app co_app_oarlock = {.kind = "oarlock", .default_node_id = OD_OARLOCK_DEFAULT_NODE_ID,
                               .columns = columns, .required = 1, .count = 2, .init = init, .node = node};
