/*
 * orac-node-oarangle: the oar attitude node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-oarangle --iface vcan0 [--node-id 64] [--stimulus FILE] [--nv FILE] [--verbose]
 *
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (interface
 * missing, stimulus file unreadable, socket error), 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <stdio.h>
#include <string.h>

#include "host_args.h"
#include "host_loop.h"
#include "host_port.h"
#include "host_source.h"
#include "oarangle_app.h"

#define PROGRAM "orac-node-oarangle"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   cluster stimulus: '#' comments, a header with the columns oar_mag_x..z,\n" \
    "                    oar_acc_x..z, rig_mag_x..z, rig_acc_x..z (raw codes) and, for a second\n" \
    "                    loom accelerometer (eq. 4.87), oar_acc2_x..z,\n" \
    "                    then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore: not used yet)\n"

#define SECOND_AXES 3

typedef struct cluster_source {
    host_source input;
    int32_t second[SECOND_AXES]; /* the second accelerometer's codes of the record just read */
    bool second_fresh;
} cluster_source;

static int read_axes(void *context, int32_t codes[OARANGLE_AXES])
{
    cluster_source *source = context;
    int32_t record[OARANGLE_AXES + SECOND_AXES];
    source->second_fresh = false;
    if (!host_source_next(&source->input, record)) {
        return OARANGLE_INPUT_ABSENT;
    }
    memcpy(codes, record, sizeof(int32_t) * OARANGLE_AXES);
    if (host_source_columns(&source->input) == OARANGLE_AXES + SECOND_AXES) {
        memcpy(source->second, &record[OARANGLE_AXES], sizeof source->second);
        source->second_fresh = true;
    }
    return OARANGLE_INPUT_OK;
}

static int read_second_accelerometer(void *context, int32_t codes[3])
{
    cluster_source *source = context;
    if (!source->second_fresh) {
        return OARANGLE_INPUT_ABSENT;
    }
    memcpy(codes, source->second, sizeof source->second);
    return OARANGLE_INPUT_OK;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_OARANGLE_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static cluster_source source; /* static: the line buffer stays off the stack */
    static const char *const columns[OARANGLE_AXES + SECOND_AXES] = {
        OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_X, OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_Y,
        OD_OARANGLE_STIMULUS_COLUMN_OAR_MAG_Z, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_X,
        OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_Y, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC_Z,
        OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_X, OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_Y,
        OD_OARANGLE_STIMULUS_COLUMN_RIG_MAG_Z, OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_X,
        OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_Y, OD_OARANGLE_STIMULUS_COLUMN_RIG_ACC_Z,
        OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_X, OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_Y,
        OD_OARANGLE_STIMULUS_COLUMN_OAR_ACC2_Z};
    if (host_source_open_optional(&source.input, PROGRAM, args.stimulus_path, columns, OARANGLE_AXES,
                                  OARANGLE_AXES + SECOND_AXES, args.verbose) != HOST_STIMULUS_OK) {
        return 1;
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    oarangle_inputs inputs = {.context = &source, .read_axes = read_axes,
                              .read_second_accelerometer = read_second_accelerometer};
    static oarangle_app app;
    if (oarangle_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr, PROGRAM ": %lu stimulus records used, %lu malformed, %u samples without reading\n",
                source.input.records, source.input.malformed, (unsigned)app.err.sensor_absent);
    }
    host_source_close(&source.input);
    host_can_close(&host.can);
    return status;
}
