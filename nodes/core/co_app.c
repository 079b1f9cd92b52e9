#include "co_app.h"

#include <string.h>

/* The hooks' context is the class (const: the node's hooks take a plain pointer); the app is the node. */
typedef union class_context {
    const co_app_class *app_class;
    void *context;
} class_context;

static const co_app_class *class_of(void *context)
{
    class_context c = {.context = context};
    return c.app_class;
}

static void on_sync(void *context, co_node *node, uint8_t counter, co_time_us rx_time_us)
{
    class_of(context)->sample(node, counter, rx_time_us);
}

static void on_state(void *context, co_node *node, co_nmt_state previous, co_nmt_state current)
{
    const co_app_class *app_class = class_of(context);
    (void)previous;
    if ((current == CO_NMT_OPERATIONAL) && (app_class->start != NULL)) {
        app_class->start(node);
    }
}

static void on_reset_application(void *context, co_node *node)
{
    const co_app_class *app_class = class_of(context);
    if (app_class->reset != NULL) {
        app_class->reset(node);
    }
}

int co_app_node_init(const co_app_class *app_class, void *app, const co_port *port, const void *inputs, uint8_t node_id)
{
    if ((app_class == NULL) || (app == NULL) || (port == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    memset(app, 0, app_class->size);
    if (inputs != NULL) {
        memcpy((uint8_t *)app + app_class->inputs_offset, inputs, app_class->inputs_size);
    }
    class_context c = {.app_class = app_class};
    co_node_hooks hooks = {c.context, on_sync, on_state, on_reset_application};
    return co_node_init(app, app_class->dictionary, port, &hooks, node_id);
}

void co_app_condition(co_node *node, unsigned condition, bool active, uint32_t info)
{
    const co_app_class *app_class = class_of(node->hooks.context);
    if ((app_class == NULL) || (app_class->conditions_offset == 0u) ||
        (condition >= CO_APP_CONDITION_INPUT_OVERRUN - CO_EMCY_APPLICATION)) {
        return;
    }
    uint16_t *raised = (uint16_t *)(void *)((uint8_t *)node + app_class->conditions_offset);
    uint16_t bit = (uint16_t)(1u << condition);
    bool was_raised = (*raised & bit) != 0u;
    if (active && !was_raised) {
        (void)co_node_emcy_raise(node, (uint8_t)(CO_EMCY_APPLICATION + condition),
                                 (uint16_t)(app_class->emcy_code_base + condition), info);
    } else if (!active && was_raised) {
        (void)co_node_emcy_clear(node, (uint8_t)(CO_EMCY_APPLICATION + condition));
    }
    *raised = active ? (uint16_t)(*raised | bit) : (uint16_t)(*raised & (uint16_t)~bit);
}

int co_app_source_read(const co_app_source *source, int32_t values[CO_APP_VALUES_MAX], int required)
{
    int count = source->next(source->context, values);
    return (count < required) ? 0 : count;
}
