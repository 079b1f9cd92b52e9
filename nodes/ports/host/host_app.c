#include "host_app.h"

#include <stdio.h>
#include <string.h>

static int next_record(void *context, int32_t values[CO_APP_VALUES_MAX])
{
    host_source *source = context;
    return host_source_next(source, values) ? host_source_columns(source) : 0;
}

int host_app_start(host_app_node *node)
{
    const co_app *app = node->app;
    bool verbose = node->args.verbose;
    if (host_source_open_optional(&node->source, node->name, node->args.stimulus_path, app->columns, app->required,
                                  app->count, verbose) != HOST_STIMULUS_OK) {
        return 1;
    }
    if (verbose && node->source.open && (host_source_columns(&node->source) < app->count)) {
        fprintf(stderr, "%s: no %s column; its values read as absent\n", node->name,
                app->columns[host_source_columns(&node->source)]);
    }
    co_port port;
    if (host_node_open(&node->host, &node->args, node->name, &port) != CO_OK) {
        host_source_close(&node->source);
        return 1;
    }
    node->opened = true;
    co_app_source source = {.context = &node->source, .next = next_record, .codes = NULL};
    if (app->init(node->slot, &port, &source, node->args.node_id) != CO_OK) {
        fprintf(stderr, "%s: cannot initialise the node\n", node->name);
        return 1;
    }
    return 0;
}

co_node *host_app_co_node(const host_app_node *node)
{
    return node->app->node(node->slot);
}

void host_app_stop(host_app_node *node)
{
    if (!node->opened) {
        return;
    }
    if (node->args.verbose) {
        fprintf(stderr, "%s: %lu stimulus records used, %lu malformed", node->name, node->source.records,
                node->source.malformed);
        /* the node is the app's first member; its counters are uint32_t each */
        const uint8_t *errors = (const uint8_t *)(const void *)host_app_co_node(node) + node->app->errors_offset;
        const char *name = node->app->error_names;
        for (uint8_t k = 0; (k < node->app->error_count) && (name != NULL); k++) {
            const char *end = strchr(name, '|');
            int length = (end != NULL) ? (int)(end - name) : (int)strlen(name);
            uint32_t value;
            memcpy(&value, errors + k * sizeof(uint32_t), sizeof value);
            if (length > 0) {
                fprintf(stderr, ", %u %.*s", (unsigned)value, length, name);
            }
            name = (end != NULL) ? end + 1 : NULL;
        }
        fprintf(stderr, "\n");
    }
    host_source_close(&node->source);
    host_can_close(&node->host.can);
    node->opened = false;
}
