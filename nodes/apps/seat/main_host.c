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
    "  --stimulus FILE   encoder stimulus: '#' comments, a header with column 'encoder_counts' (and\n" \
    "                    optionally 'sync_latch_us', the node's us counter latched at that SYNC),\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file for 0x1010/0x1011 (none: store refused)\n"

/* The stimulus record of this SYNC: the encoder count and, when the file has the column, the latch. */
typedef struct seat_source {
    host_source source;
    int32_t latch_us;
    bool have_latch;
} seat_source;

static int read_encoder(void *context, int32_t *counts)
{
    seat_source *s = context;
    int32_t values[2] = {0, 0};
    s->have_latch = false;
    if (!host_source_next(&s->source, values)) {
        return SEAT_INPUT_ABSENT;
    }
    *counts = values[0];
    s->latch_us = values[1];
    s->have_latch = host_source_columns(&s->source) == 2;
    return SEAT_INPUT_OK;
}

/* The simulated node's latch is the stimulus's (the host's own clock is not the simulated bus's: the
 * stimulus is indexed by SYNC, and a sandbox may run slower than real time). */
static int read_latch(void *context, co_time_us rx_time_us, uint32_t *latch_us)
{
    const seat_source *s = context;
    (void)rx_time_us;
    if (!s->have_latch) {
        return SEAT_INPUT_ABSENT;
    }
    *latch_us = (uint32_t)s->latch_us;
    return SEAT_INPUT_OK;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_SEAT_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static seat_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[] = {OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS, OD_SEAT_STIMULUS_COLUMN_SYNC_LATCH_US};
    if (host_source_open_optional(&source.source, PROGRAM, args.stimulus_path, columns, 1, 2, args.verbose) !=
        HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    seat_inputs inputs = {.context = &source, .read_encoder = read_encoder, .read_latch = read_latch};
    static seat_app app;
    if (seat_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr, PROGRAM ": %lu stimulus records used, %lu malformed, %u samples without reading\n",
                source.source.records, source.source.malformed, (unsigned)app.err.sensor_absent);
    }
    host_source_close(&source.source);
    host_can_close(&host.can);
    return status;
}
