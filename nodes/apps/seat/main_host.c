/*
 * orac-node-seat: the seat node on a Linux host (SocketCAN + stimulus file).
 *
 *   orac-node-seat --iface vcan0 [--node-id 32] [--stimulus FILE] [--nv FILE] [--verbose]
 *
 * Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (interface
 * missing, stimulus file unreadable, socket error), 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "host_loop.h"
#include "host_port.h"
#include "host_stimulus.h"
#include "seat_app.h"

#define PROGRAM "orac-node-seat"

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

static void usage(FILE *out)
{
    fprintf(out,
            "usage: " PROGRAM " --iface IFACE [--node-id ID] [--stimulus FILE] [--nv FILE] [--verbose]\n"
            "  --iface IFACE     SocketCAN interface, e.g. vcan0 (required)\n"
            "  --node-id ID      CANopen node id 1..127 (default %u)\n"
            "  --stimulus FILE   encoder stimulus: '#' comments, a header with column 'encoder_counts',\n"
            "                    then one record per SYNC received while OPERATIONAL\n"
            "  --nv FILE         non-volatile storage file for 0x1010/0x1011 (none: store refused)\n"
            "  --verbose         report state changes and stimulus progress on stderr\n",
            (unsigned)OD_SEAT_DEFAULT_NODE_ID);
}

static int bad_arguments(const char *message, const char *value)
{
    fprintf(stderr, PROGRAM ": %s%s%s\n", message, (value != NULL) ? ": " : "", (value != NULL) ? value : "");
    usage(stderr);
    return 2;
}

int main(int argc, char **argv)
{
    static const struct option options[] = {
        {"iface", required_argument, NULL, 'i'},   {"node-id", required_argument, NULL, 'n'},
        {"stimulus", required_argument, NULL, 's'}, {"nv", required_argument, NULL, 'v'},
        {"verbose", no_argument, NULL, 'V'},        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *interface = NULL;
    const char *stimulus_path = NULL;
    const char *nv_path = NULL;
    long node_id = (long)OD_SEAT_DEFAULT_NODE_ID;
    bool verbose = false;
    opterr = 0;
    int option;
    while ((option = getopt_long(argc, argv, ":i:n:s:v:Vh", options, NULL)) != -1) {
        switch (option) {
        case 'i':
            interface = optarg;
            break;
        case 'n': {
            char *end = NULL;
            errno = 0;
            node_id = strtol(optarg, &end, 0);
            if ((errno != 0) || (end == optarg) || (*end != '\0') || (node_id < 1) || (node_id > 127)) {
                return bad_arguments("--node-id must be an integer 1..127", optarg);
            }
            break;
        }
        case 's':
            stimulus_path = optarg;
            break;
        case 'v':
            nv_path = optarg;
            break;
        case 'V':
            verbose = true;
            break;
        case 'h':
            usage(stdout);
            return 0;
        case ':':
            return bad_arguments("option needs a value", argv[optind - 1]);
        default:
            return bad_arguments("unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc) {
        return bad_arguments("unexpected argument", argv[optind]);
    }
    if (interface == NULL) {
        return bad_arguments("--iface is required", NULL);
    }

    static encoder_source source; /* static: the line buffer stays off the stack */
    source.verbose = verbose;
    if (stimulus_path != NULL) {
        if (host_stimulus_open(&source.stimulus, stimulus_path, OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS) !=
            HOST_STIMULUS_OK) {
            return 1;
        }
        source.open = true;
    }

    static host_port host;
    char message[160];
    if (host_can_open(&host.can, interface, message, sizeof message) != CO_OK) {
        fprintf(stderr, PROGRAM ": %s\n", message);
        return 1;
    }
    host.nv.path = nv_path;
    co_port port = host_port_interface(&host);
    seat_inputs inputs = {.context = &source, .read_encoder = read_encoder};
    static seat_app app;
    if (seat_app_init(&app, &port, &inputs, (uint8_t)node_id) != CO_OK) {
        fprintf(stderr, PROGRAM ": cannot initialise the node\n");
        return 1;
    }
    int status = host_loop_run(&app.node, &host.can, PROGRAM, verbose);
    if (verbose) {
        fprintf(stderr, PROGRAM ": %lu stimulus records used, %lu malformed, %u samples without reading\n",
                source.records, source.malformed, (unsigned)app.err.sensor_absent);
    }
    host_stimulus_close(&source.stimulus);
    host_can_close(&host.can);
    return status;
}
