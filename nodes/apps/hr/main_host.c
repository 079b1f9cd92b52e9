/*
 * orac-node-hr: the hr node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-hr --iface vcan0 [--node-id N] [--stimulus FILE] [--nv FILE] [--verbose]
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
#include "hr_app.h"

#define PROGRAM "orac-node-hr"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   stimulus: '#' comments, a header with columns 'beat_count', 'last_beat_age_us',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

/* One record: the beat count, then the age of the last beat. */
static int read_stimulus(void *context, int32_t *beat_count, int32_t *last_beat_age_us)
{
    int32_t values[2];
    if (!host_source_next(context, values)) {
        return HR_INPUT_ABSENT;
    }
    *beat_count = values[0];
    *last_beat_age_us = values[1];
    return HR_INPUT_OK;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_HR_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static host_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[] = {OD_HR_STIMULUS_COLUMN_BEAT_COUNT, OD_HR_STIMULUS_COLUMN_LAST_BEAT_AGE_US};
    if (host_source_open(&source, PROGRAM, args.stimulus_path, columns, (int)(sizeof columns / sizeof columns[0]),
                         args.verbose) != HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    hr_inputs inputs = {.context = &source, .read = read_stimulus};
    static hr_app app;
    if (hr_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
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
