/* The oarlock app for the emulator and board mains (core/co_app.h): bridge code, optional sweep code; with a
 * source that has `codes`, every bridge code converted since the previous SYNC. */
#include "co_app.h"
#include "oarlock_app.h"

typedef struct slot {
    oarlock_app app;
    co_app_source source;
    int32_t record[CO_APP_VALUES_MAX];
    int record_count; /* values of this SYNC's record (read_bridge reads, read_sweep follows) */
} slot;
static slot slots[CO_APP_INSTANCES];

static int read_bridge(void *context, int32_t *codes, uint32_t capacity, uint32_t *count)
{
    slot *self = context;
    *count = 0;
    self->record_count = (capacity < 1u) ? 0 : self->source.next(self->source.context, self->record);
    if (self->record_count < 1) {
        self->record_count = 0;
        return OARLOCK_INPUT_ABSENT;
    }
    if (self->source.codes != NULL) { /* every code since the previous SYNC (a board's converter queue) */
        *count = self->source.codes(self->source.context, 0u, codes, capacity);
        return (*count > 0u) ? OARLOCK_INPUT_OK : OARLOCK_INPUT_ABSENT;
    }
    codes[0] = self->record[0];
    *count = 1;
    return OARLOCK_INPUT_OK;
}

static int read_sweep(void *context, int32_t *code)
{
    const slot *self = context;
    if (self->record_count < 2) {
        return OARLOCK_INPUT_ABSENT;
    }
    *code = self->record[1];
    return OARLOCK_INPUT_OK;
}

static int init(uint8_t index, const co_port *port, const co_app_source *input, uint8_t node_id)
{
    if (index >= CO_APP_INSTANCES) {
        return CO_ERR_ARGUMENT;
    }
    slot *self = &slots[index];
    self->source = *input;
    oarlock_inputs inputs = {.context = self, .read_bridge = read_bridge, .read_sweep = read_sweep};
    return oarlock_app_init(&self->app, port, &inputs, node_id);
}

static co_node *node(uint8_t index) { return &slots[index].app.node; }

static const char *const columns[] = {OD_OARLOCK_STIMULUS_COLUMN_BRIDGE_CODE, OD_OARLOCK_STIMULUS_COLUMN_SWEEP_CODE};

const co_app co_app_oarlock = {.kind = "oarlock", .default_node_id = OD_OARLOCK_DEFAULT_NODE_ID,
                               .columns = columns, .required = 1, .count = 2, .init = init, .node = node};
