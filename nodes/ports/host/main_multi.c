/*
 * orac-node-multi: several host-built nodes in one process, each its own CANopen node on its own CAN_RAW
 * socket (its own kernel filter, node id, stimulus and NV file), all served by one poll() loop
 * (host_loop_run_many). At most one node of each kind (CO_APP_INSTANCES: the generated object dictionary
 * is one global per kind), so a rower's seat, stretcher, heart-rate, oarlock and oar attitude nodes share
 * a process and an eight's 41 nodes are 8 processes instead of 41: what the one-CPU sandbox (User-Mode
 * Linux) spends switching between them goes to the bus instead.
 *
 *   orac-node-multi --iface vcan0 [--verbose] --node KIND[:ID] [--stimulus FILE] [--nv FILE] [--node ...]
 *
 * --stimulus and --nv apply to the --node before them; ID defaults to the kind's default node id. The
 * apps are their descriptors (core/co_app.h): the same code as orac-node-KIND, the board and the emulator.
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure, 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "co_apps.h"
#include "host_app.h"
#include "host_loop.h"

#define PROGRAM "orac-node-multi"

static host_app_node instances[HOST_LOOP_MAX_NODES]; /* static: the sources' line buffers stay off the stack */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: " PROGRAM " --iface IFACE [--verbose] --node KIND[:ID] [--stimulus FILE] [--nv FILE] "
            "[--node ...]\n"
            "  --iface IFACE     SocketCAN interface every node opens (e.g. vcan0)\n"
            "  --node KIND[:ID]  one more node: KIND seat, oarlock, stretcher, oarangle, boat or hr; ID 1..127\n"
            "                    (decimal or 0x hex; default the kind's); at most %d nodes, %d of a kind (each\n"
            "                    kind's object dictionary is one per process: a second seat needs a second process)\n"
            "  --stimulus FILE   the last --node's stimulus (the columns orac-node-KIND --help names)\n"
            "  --nv FILE         the last --node's non-volatile storage file (0x1010/0x1011)\n"
            "  --verbose         state changes and counters on stderr\n",
            HOST_LOOP_MAX_NODES, CO_APP_INSTANCES);
}

static int bad(const char *reason, const char *value)
{
    fprintf(stderr, PROGRAM ": %s%s%s\n", reason, value ? ": " : "", value ? value : "");
    usage(stderr);
    return 2;
}

/* The index in co_apps of the kind named by kind[0..length), or CO_APP_KINDS. */
static size_t find_app(const char *kind, size_t length)
{
    size_t i = 0;
    while ((i < CO_APP_KINDS) &&
           !((strlen(co_apps[i]->kind) == length) && (strncmp(co_apps[i]->kind, kind, length) == 0))) {
        i++;
    }
    return i;
}

/* "KIND[:ID]" into a new instance; 0, or an exit status. */
static int add_node(const char *spec, size_t *count, uint8_t used[CO_APP_KINDS])
{
    if (*count >= HOST_LOOP_MAX_NODES) {
        return bad("too many nodes", spec);
    }
    const char *colon = strchr(spec, ':');
    size_t kind_length = (colon != NULL) ? (size_t)(colon - spec) : strlen(spec);
    size_t kind_index = find_app(spec, kind_length);
    if (kind_index >= CO_APP_KINDS) {
        return bad("unknown node kind", spec);
    }
    const co_app *app = co_apps[kind_index];
    long id = app->default_node_id;
    if (colon != NULL) {
        char *end = NULL;
        id = strtol(colon + 1, &end, 0);
        if ((end == colon + 1) || (*end != '\0') || (id < 1) || (id > 127)) {
            return bad("the node id must be an integer 1..127", spec);
        }
    }
    if (used[kind_index] >= CO_APP_INSTANCES) {
        return bad("a process runs one node of each kind (the generated object dictionary is one per kind); start "
                   "another process for this one",
                   spec);
    }
    for (size_t i = 0; i < *count; i++) {
        if (instances[i].args.node_id == (uint8_t)id) {
            return bad("node id given twice", spec);
        }
    }
    host_app_node *node = &instances[*count];
    memset(node, 0, sizeof *node);
    node->app = app;
    node->slot = used[kind_index]++;
    node->args.node_id = (uint8_t)id;
    (void)snprintf(node->name, sizeof node->name, "orac-node-%s[%ld]", app->kind, id);
    (*count)++;
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option options[] = {{"iface", required_argument, NULL, 'i'},
                                            {"node", required_argument, NULL, 'n'},
                                            {"stimulus", required_argument, NULL, 's'},
                                            {"nv", required_argument, NULL, 'V'},
                                            {"verbose", no_argument, NULL, 'v'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    const char *interface = NULL;
    bool verbose = false;
    size_t count = 0;
    uint8_t used[CO_APP_KINDS] = {0};
    int option;
    opterr = 0;
    while ((option = getopt_long(argc, argv, "+i:n:s:V:vh", options, NULL)) != -1) {
        int status = 0;
        switch (option) {
        case 'i': interface = optarg; break;
        case 'n': status = add_node(optarg, &count, used); break;
        case 's':
        case 'V':
            if (count == 0) {
                return bad("--stimulus and --nv follow the --node they belong to", optarg);
            }
            if (option == 's') {
                instances[count - 1].args.stimulus_path = optarg;
            } else {
                instances[count - 1].args.nv_path = optarg;
            }
            break;
        case 'v': verbose = true; break;
        case 'h': usage(stdout); return 0;
        default: return bad("unknown option or missing value", argv[optind - 1]);
        }
        if (status != 0) {
            return status;
        }
    }
    if (optind < argc) {
        return bad("unexpected argument", argv[optind]);
    }
    if ((interface == NULL) || (count == 0)) {
        return bad("--iface and at least one --node are required", NULL);
    }
    static co_node *nodes[HOST_LOOP_MAX_NODES];
    static host_can *cans[HOST_LOOP_MAX_NODES];
    static const char *names[HOST_LOOP_MAX_NODES];
    int status = 0;
    for (size_t i = 0; (i < count) && (status == 0); i++) {
        host_app_node *node = &instances[i];
        node->args.interface = interface;
        node->args.verbose = verbose;
        status = host_app_start(node);
        nodes[i] = host_app_co_node(node);
        cans[i] = &node->host.can;
        names[i] = node->name;
    }
    if (status == 0) {
        status = host_loop_run_many(nodes, cans, names, count, verbose);
    }
    for (size_t i = 0; i < count; i++) {
        host_app_stop(&instances[i]);
    }
    return status;
}
