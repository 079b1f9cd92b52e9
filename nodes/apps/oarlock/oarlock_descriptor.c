/* The oarlock app for the host, emulator and board mains (core/co_app.h): bridge code, optional sweep code;
 * with a source that has `codes`, every bridge code converted since the previous SYNC. */
#include <stddef.h>

#include "co_app.h"
#include "oarlock_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   bridge stimulus: '#' comments, a header with column 'bridge_code' (and\n"                     \
    "                    optionally 'sweep_code'), then one record per SYNC received while OPERATIONAL\n"              \
    "  --nv FILE         non-volatile storage file (store/restore)\n"

typedef struct slot {
    oarlock_app app;
    co_app_source source;
    int32_t record[CO_APP_VALUES_MAX];
    int record_count; /* values of this SYNC's record (read_bridge reads, read_sweep follows) */
} slot;

static int read_bridge(void *context, int32_t *codes, uint32_t capacity, uint32_t *count)
{
    slot *self = context;
    *count = 0;
    self->record_count = (capacity < 1u) ? 0 : co_app_source_read(&self->source, self->record, 1);
    if (self->record_count == 0) {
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

/* The sweep code of the record read_bridge took this SYNC (called after it). */
static int read_sweep(void *context, int32_t *code)
{
    const slot *self = context;
    if (self->record_count < 2) {
        return OARLOCK_INPUT_ABSENT;
    }
    *code = self->record[1];
    return OARLOCK_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    oarlock_inputs inputs = {.context = self, .read_bridge = read_bridge, .read_sweep = read_sweep};
    return oarlock_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_DESCRIPTOR(co_app_oarlock, OD_OARLOCK_APP_FIELDS, 1, slot, start, oarlock_app,
                  "without reading|saturated|out of range|tares refused|tares done||", STIMULUS_HELP);
