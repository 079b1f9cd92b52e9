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
#include "host_stimulus.h"
#include "seat_app.h"

#define PROGRAM "orac-node-seat"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   encoder stimulus: '#' comments, a header with column 'encoder_counts',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file for 0x1010/0x1011 (none: store refused)\n"

typedef struct encoder_source {
    host_stimulus stimulus;
    bool open;
    bool exhausted;
    bool verbose;
    unsigned long records;
    unsigned long malformed;
} encoder_source;

static int read_encoder(void *context, int32_t *counts)
{
    encoder_source *source = context;
    if (!source->open || source->exhausted) {
        return SEAT_INPUT_ABSENT;
    }
    int result = host_stimulus_next_int32(&source->stimulus, counts);
    if (result == HOST_STIMULUS_OK) {
        source->records++;
        return SEAT_INPUT_OK;
    }
    if (result == HOST_STIMULUS_END) {
        source->exhausted = true;
        if (source->verbose) {
            fprintf(stderr, PROGRAM ": stimulus exhausted after %lu records; samples now flagged sensor_absent\n",
                    source->records);
        }
    } else {
        source->malformed++; /* the reader has named file and line on stderr */
    }
    return SEAT_INPUT_ABSENT;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_SEAT_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static encoder_source source; /* static: the line buffer stays off the stack */
    source.verbose = args.verbose;
    if (args.stimulus_path != NULL) {
        if (host_stimulus_open(&source.stimulus, args.stimulus_path, OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS) !=
            HOST_STIMULUS_OK) {
            return 1;
        }
        source.open = true;
    }

    static host_port host;
    char message[160];
    if (host_can_open(&host.can, args.interface, message, sizeof message) != CO_OK) {
        fprintf(stderr, PROGRAM ": %s\n", message);
        return 1;
    }
    host.nv.path = args.nv_path;
    co_port port = host_port_interface(&host);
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
    host_stimulus_close(&source.stimulus);
    host_can_close(&host.can);
    return status;
}
