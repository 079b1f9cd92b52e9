/*
 * orac-node-boat: the boat node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-boat --iface vcan0 [--node-id N] [--stimulus FILE] [--nv FILE] [--verbose]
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
#include "boat_app.h"

#define PROGRAM "orac-node-boat"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   stimulus: '#' comments, a header with columns 'acc_x', 'acc_y', 'acc_z',\n" \
    "                    'impeller_pulses',\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

/* One record: the three accelerometer codes, then the impeller pulse count. */
static int read_stimulus(void *context, int32_t acc_codes[3], int32_t *pulses)
{
    int32_t values[4];
    if (!host_source_next(context, values)) {
        return BOAT_INPUT_ABSENT;
    }
    acc_codes[0] = values[0];
    acc_codes[1] = values[1];
    acc_codes[2] = values[2];
    *pulses = values[3];
    return BOAT_INPUT_OK;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_BOAT_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static host_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[] = {OD_BOAT_STIMULUS_COLUMN_ACC_X, OD_BOAT_STIMULUS_COLUMN_ACC_Y,
                                          OD_BOAT_STIMULUS_COLUMN_ACC_Z, OD_BOAT_STIMULUS_COLUMN_IMPELLER_PULSES};
    if (host_source_open(&source, PROGRAM, args.stimulus_path, columns, (int)(sizeof columns / sizeof columns[0]),
                         args.verbose) != HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    boat_inputs inputs = {.context = &source, .read = read_stimulus};
    static boat_app app;
    if (boat_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr,
                PROGRAM ": %lu stimulus records used, %lu malformed, %u without reading, %u accelerometer faults, "
                        "%u impeller stopped, %u suspected missing pulses\n",
                source.records, source.malformed, (unsigned)app.err.sensor_absent, (unsigned)app.err.accel_fault,
                (unsigned)app.err.impeller_stopped, (unsigned)app.err.pulse_missing);
    }
    host_source_close(&source);
    host_can_close(&host.can);
    return status;
}
