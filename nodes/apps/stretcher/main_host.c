/*
 * orac-node-stretcher: the stretcher (foot plate) force node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-stretcher --iface vcan0 [--node-id 80] [--stimulus FILE] [--nv FILE] [--verbose]
 *
 * The stimulus file has the columns ch1 .. ch6 (24-bit half-bridge codes),
 * one record per SYNC received while OPERATIONAL.
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (interface
 * missing, stimulus file unreadable, socket error), 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <stdio.h>

#include "host_args.h"
#include "host_loop.h"
#include "host_port.h"
#include "host_stimulus.h"
#include "stretcher_app.h"

#define PROGRAM "orac-node-stretcher"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   plate stimulus: '#' comments, a header with columns 'ch1' .. 'ch6',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore)\n"

typedef struct plate_source {
    host_stimulus stimulus;
    bool open;
    bool exhausted;
    bool verbose;
    unsigned long records;
    unsigned long malformed;
} plate_source;

static int read_channels(void *context, int32_t codes[SL_CHANNELS])
{
    plate_source *source = context;
    if (!source->open || source->exhausted) {
        return STRETCHER_INPUT_ABSENT;
    }
    int result = host_stimulus_next_columns(&source->stimulus, codes);
    if (result == HOST_STIMULUS_OK) {
        source->records++;
        return STRETCHER_INPUT_OK;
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
    return STRETCHER_INPUT_ABSENT;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_STRETCHER_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static plate_source source; /* static: the line buffer stays off the stack */
    source.verbose = args.verbose;
    if (args.stimulus_path != NULL) {
        static const char *const columns[SL_CHANNELS] = {
            OD_STRETCHER_STIMULUS_COLUMN_CH1, OD_STRETCHER_STIMULUS_COLUMN_CH2, OD_STRETCHER_STIMULUS_COLUMN_CH3,
            OD_STRETCHER_STIMULUS_COLUMN_CH4, OD_STRETCHER_STIMULUS_COLUMN_CH5, OD_STRETCHER_STIMULUS_COLUMN_CH6};
        if (host_stimulus_open_columns(&source.stimulus, args.stimulus_path, columns, SL_CHANNELS) !=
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
    stretcher_inputs inputs = {.context = &source, .read_channels = read_channels};
    static stretcher_app app;
    if (stretcher_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr,
                PROGRAM ": %lu stimulus records used, %lu malformed; %u without reading, %u saturated, "
                        "%u out of range, %u starts without calibration\n",
                source.records, source.malformed, (unsigned)app.err.sensor_absent, (unsigned)app.err.saturated,
                (unsigned)app.err.out_of_range, (unsigned)app.err.configuration);
    }
    host_stimulus_close(&source.stimulus);
    host_can_close(&host.can);
    return status;
}
