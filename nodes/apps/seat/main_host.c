/*
 * orac-node-seat: the seat node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-seat --iface vcan0 [--node-id 32] [--stimulus FILE] [--nv FILE] [--verbose]
 *
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (interface
 * missing, stimulus file unreadable, socket error), 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <stdio.h>

#include "host_args.h"
#include "host_loop.h"
#include "host_port.h"
#include "host_source.h"
#include "seat_app.h"

#define PROGRAM "orac-node-seat"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   encoder stimulus: '#' comments, a header with column 'encoder_counts',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file for 0x1010/0x1011 (none: store refused)\n"

static int read_encoder(void *context, int32_t *counts)
{
    return host_source_next(context, counts) ? SEAT_INPUT_OK : SEAT_INPUT_ABSENT;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_SEAT_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static host_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[] = {OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS};
    if (host_source_open(&source, PROGRAM, args.stimulus_path, columns, 1, args.verbose) != HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    seat_inputs inputs = {.context = &source, .read_encoder = read_encoder};
    static seat_app app;
    if (seat_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr, PROGRAM ": %lu stimulus records used, %lu malformed, %u samples without reading\n",
                source.records, source.malformed, (unsigned)app.err.sensor_absent);
    }
    host_source_close(&source);
    host_can_close(&host.can);
    return status;
}
