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
#include "host_stimulus.h"
#include "hr_app.h"

#define PROGRAM "orac-node-hr"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   stimulus: '#' comments, a header with columns 'beat_count', 'last_beat_age_us',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

typedef struct stimulus_source {
    host_stimulus stimulus;
    bool open;
    bool exhausted;
    bool verbose;
    unsigned long records;
    unsigned long malformed;
} stimulus_source;

static int next_record(stimulus_source *source, int32_t values[])
{
    if (!source->open || source->exhausted) {
        return -1;
    }
    int result = host_stimulus_next_columns(&source->stimulus, values);
    if (result == HOST_STIMULUS_OK) {
        source->records++;
        return 0;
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
    return -1;
}

static int read_stimulus(void *context, int32_t *beat_count, int32_t *last_beat_age_us)
{
    int32_t values[2];
    if (next_record(context, values) != 0) {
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

    static stimulus_source source; /* static: the line buffer stays off the stack */
    source.verbose = args.verbose;
    if (args.stimulus_path != NULL) {
        static const char *const columns[] = {OD_HR_STIMULUS_COLUMN_BEAT_COUNT, OD_HR_STIMULUS_COLUMN_LAST_BEAT_AGE_US};
        if (host_stimulus_open_columns(&source.stimulus, args.stimulus_path, columns,
                                       (int)(sizeof columns / sizeof columns[0])) != HOST_STIMULUS_OK) {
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
    host_stimulus_close(&source.stimulus);
    host_can_close(&host.can);
    return status;
}
