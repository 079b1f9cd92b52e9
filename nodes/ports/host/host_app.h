/*
 * ORAC host port: one node of any kind (its descriptor, core/co_app.h) on SocketCAN with the stimulus file
 * as its source; what the host mains (main_host.c, one node a process; main_multi.c, several) share.
 */
#ifndef ORAC_HOST_APP_H
#define ORAC_HOST_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "co_app.h"
#include "host_args.h"
#include "host_port.h"
#include "host_source.h"

#define HOST_APP_NAME_MAX 40

typedef struct host_app_node {
    const co_app *app;
    uint8_t slot;        /* the app's instance (< CO_APP_INSTANCES) */
    host_node_args args; /* interface, node id, stimulus and NV paths, verbose */
    host_port host;
    host_source source;
    bool opened;                  /* the source and the CAN socket are open */
    char name[HOST_APP_NAME_MAX]; /* prefixes its messages */
} host_app_node;

/*
 * Open the stimulus (the app's columns, its optional ones all or none) and the CAN interface, and initialise
 * the app's instance on them (boot-up sent). Returns 0, or 1 after a message on stderr. The node must be
 * static (the source's line buffer).
 */
int host_app_start(host_app_node *node);

/* The node's co_node (after host_app_start). */
co_node *host_app_co_node(const host_app_node *node);

/* With args.verbose, "name: N stimulus records used, M malformed, <the app's counters>" on stderr; then close
 * the source and the socket (nothing when they were not opened). */
void host_app_stop(host_app_node *node);

#endif /* ORAC_HOST_APP_H */
