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
#include "host_source.h"
#include "stretcher_app.h"

#define PROGRAM "orac-node-stretcher"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   plate stimulus: '#' comments, a header with columns 'ch1' .. 'ch6',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore)\n"

static int read_channels(void *context, int32_t codes[SL_CHANNELS])
{
    return host_source_next(context, codes) ? STRETCHER_INPUT_OK : STRETCHER_INPUT_ABSENT;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_STRETCHER_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static host_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[SL_CHANNELS] = {
        OD_STRETCHER_STIMULUS_COLUMN_CH1, OD_STRETCHER_STIMULUS_COLUMN_CH2, OD_STRETCHER_STIMULUS_COLUMN_CH3,
        OD_STRETCHER_STIMULUS_COLUMN_CH4, OD_STRETCHER_STIMULUS_COLUMN_CH5, OD_STRETCHER_STIMULUS_COLUMN_CH6};
    if (host_source_open(&source, PROGRAM, args.stimulus_path, columns, SL_CHANNELS, args.verbose) !=
        HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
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
    host_source_close(&source);
    host_can_close(&host.can);
    return status;
}
