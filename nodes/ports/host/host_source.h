/*
 * ORAC host port: what every host node program's main shares: the stimulus
 * file as the node's sensor source, and the CAN/port start-up.
 *
 * A source without a stimulus file, one that has run out of records, and a
 * malformed record all read as "no sample": the application flags those
 * samples sensor_absent, as a node whose sensor is unplugged would.
 */
#ifndef ORAC_HOST_SOURCE_H
#define ORAC_HOST_SOURCE_H

#include <stdbool.h>
#include <stdint.h>

#include "host_args.h"
#include "host_port.h"
#include "host_stimulus.h"

typedef struct host_source {
    host_stimulus stimulus;
    const char *program; /* prefixes the verbose "exhausted" message */
    bool open;           /* a stimulus file was given and opened */
    bool exhausted;      /* the file has no more records */
    bool verbose;
    unsigned long records;   /* records read and used */
    unsigned long malformed; /* records skipped (each named on stderr by the reader) */
} host_source;

/*
 * Clear *source and, when path is not NULL, open it with the columns
 * columns[0..count-1] (count <= HOST_STIMULUS_COLUMNS_MAX). A NULL path is
 * no stimulus: every read is absent. Returns HOST_STIMULUS_OK, or
 * HOST_STIMULUS_ERROR (reason on stderr; the source reads as absent).
 * The source holds the reader's line buffer: make it static, not a local.
 */
int host_source_open(host_source *source, const char *program, const char *path, const char *const columns[],
                     int count, bool verbose);

/*
 * The next record's values, in the order the columns were named, into
 * values[0..count-1]. Returns false (values untouched) when there is no
 * sample: no stimulus, the file exhausted (said once on stderr when
 * verbose) or the record malformed (counted in source->malformed).
 */
bool host_source_next(host_source *source, int32_t values[]);

/* As host_source_open, with columns[required..count-1] optional (all or none, no message when absent);
 * host_source_columns() then says how many each record gives. */
int host_source_open_optional(host_source *source, const char *program, const char *path,
                              const char *const columns[], int required, int count, bool verbose);

static inline int host_source_columns(const host_source *source)
{
    return source->open ? source->stimulus.selected_count : 0;
}

void host_source_close(host_source *source);

/*
 * Open the CAN interface args->interface and fill *port with the host's
 * co_port (NV file args->nv_path). Returns CO_OK, or host_can_open's
 * negative code after printing "program: reason" on stderr.
 */
int host_node_open(host_port *host, const host_node_args *args, const char *program, co_port *port);

#endif /* ORAC_HOST_SOURCE_H */
