/*
 * orac-node-oarlock: the oarlock force node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-oarlock --iface vcan0 [--node-id 48] [--stimulus FILE] [--nv FILE] [--verbose]
 *
 * The stimulus file has the columns bridge_code and (optional) sweep_code,
 * one record per SYNC received while OPERATIONAL (one ADC sample per SYNC).
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (interface
 * missing, stimulus file unreadable, socket error), 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <stdio.h>

#include "host_args.h"
#include "host_loop.h"
#include "host_port.h"
#include "host_source.h"
#include "oarlock_app.h"

#define PROGRAM "orac-node-oarlock"

/* this node's --stimulus columns and --nv, for host_node_args_parse's usage text */
#define STIMULUS_HELP \
    "  --stimulus FILE   bridge stimulus: '#' comments, a header with column 'bridge_code' (and\n" \
    "                    optionally 'sweep_code'), then one record per SYNC received while OPERATIONAL\n" \
    "  --nv FILE         non-volatile storage file (store/restore)\n"

typedef struct bridge_source {
    host_source input;
    bool has_sweep;
    bool record_valid; /* the record of this SYNC was read (by read_bridge) */
    int32_t values[2];
} bridge_source;

static int read_bridge(void *context, int32_t *codes, uint32_t capacity, uint32_t *count)
{
    bridge_source *source = context;
    source->record_valid = false;
    *count = 0;
    if ((capacity < 1u) || !host_source_next(&source->input, source->values)) {
        return OARLOCK_INPUT_ABSENT;
    }
    source->record_valid = true;
    codes[0] = source->values[0];
    *count = 1;
    return OARLOCK_INPUT_OK;
}

/* The sweep code of the record read_bridge took this SYNC (called after it). */
static int read_sweep(void *context, int32_t *code)
{
    bridge_source *source = context;
    if (!source->record_valid || !source->has_sweep) {
        return OARLOCK_INPUT_ABSENT;
    }
    *code = source->values[1];
    return OARLOCK_INPUT_OK;
}

int main(int argc, char **argv)
{
    host_node_args args;
    int parsed = host_node_args_parse(argc, argv, PROGRAM, OD_OARLOCK_DEFAULT_NODE_ID, STIMULUS_HELP, &args);
    if (parsed != HOST_NODE_ARGS_RUN) {
        return parsed;
    }

    static bridge_source source; /* static: the line buffer stays off the stack */
    /* a file without the sweep column is fine: try both, then the bridge alone */
    static const char *const both[] = {OD_OARLOCK_STIMULUS_COLUMN_BRIDGE_CODE, OD_OARLOCK_STIMULUS_COLUMN_SWEEP_CODE};
    if (host_source_open(&source.input, PROGRAM, args.stimulus_path, both, 2, args.verbose) == HOST_STIMULUS_OK) {
        source.has_sweep = source.input.open;
    } else if (host_source_open(&source.input, PROGRAM, args.stimulus_path, both, 1, args.verbose) !=
               HOST_STIMULUS_OK) {
        return 1;
    } else if (args.verbose) {
        fprintf(stderr, PROGRAM ": no sweep_code column; sweep flagged sweep_absent\n");
    }

    static host_port host;
    co_port port;
    if (host_node_open(&host, &args, PROGRAM, &port) != CO_OK) {
        return 1;
    }
    oarlock_inputs inputs = {.context = &source, .read_bridge = read_bridge, .read_sweep = read_sweep};
    static oarlock_app app;
    if (oarlock_app_init(&app, &port, &inputs, args.node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, args.verbose);
    if (args.verbose) {
        fprintf(stderr,
                PROGRAM ": %lu stimulus records used, %lu malformed; %u without reading, %u saturated, "
                        "%u out of range, %u tares done, %u refused\n",
                source.input.records, source.input.malformed, (unsigned)app.err.sensor_absent,
                (unsigned)app.err.saturated, (unsigned)app.err.out_of_range, (unsigned)app.err.tare_done,
                (unsigned)app.err.tare_refused);
    }
    host_source_close(&source.input);
    host_can_close(&host.can);
    return status;
}
