/*
 * ORAC application descriptor: what a port's main needs to run one node
 * kind, so the emulator main and the board main are one file each for every
 * kind (apps/<kind>/<kind>_descriptor.c defines `co_app_<kind>`).
 *
 * The sensor inputs of every app are one record of raw integer codes per
 * SYNC, in the order of the app's stimulus columns (protocol/nodes/<kind>.toml):
 * from the simulator's stimulus file on the host and in the emulator, from
 * the board's drivers (latched at SYNC) on the reference board.
 */
#ifndef ORAC_CO_APP_H
#define ORAC_CO_APP_H

#include <stdint.h>

#include "co_node.h"
#include "port.h"

#define CO_APP_VALUES_MAX 16

/* Instances of each app one image can run. 1: the generated object dictionary is one per kind (its RAM
 * `od_<kind>` is a global the app and the dictionary's entries address directly), so two nodes of a kind
 * cannot share a process. The slots are what a per-instance dictionary would fill. */
#ifndef CO_APP_INSTANCES
#define CO_APP_INSTANCES 1
#endif

typedef struct co_app_source {
    void *context;
    /* This SYNC's record into values[0..]: returns how many values it holds (the app's required
     * columns at least, optional ones all or none), or 0 when there is no sample. */
    int (*next)(void *context, int32_t values[CO_APP_VALUES_MAX]);
    /* Optional (NULL: every column is one value per SYNC, from next). The codes of `column` converted since
     * the previous SYNC, oldest first, into codes[0..capacity): how many (0: none, the column is absent this
     * SYNC). Called after next in the same SYNC; next's value of that column is the newest of these. A port
     * whose converter dropped codes (a full queue, more than capacity) counts them and raises
     * CO_APP_CONDITION_INPUT_OVERRUN on the node itself. */
    uint32_t (*codes)(void *context, uint8_t column, int32_t *codes, uint32_t capacity);
} co_app_source;

/* The EMCY condition a port raises (co_node_emcy_raise) for a SYNC whose input lost converter codes
 * (info: the codes lost), and clears at the first SYNC without: the last application condition, which no
 * app uses for its own. Code 0xFF00: device specific (CiA 301 Table 21); the apps use 0xFF01 upwards. */
#define CO_APP_CONDITION_INPUT_OVERRUN 15u
#define CO_APP_EMCY_CODE_INPUT_OVERRUN 0xFF00u

typedef struct co_app {
    const char *kind;
    uint8_t default_node_id;
    const char *const *columns; /* stimulus column names, in record order */
    uint8_t required;           /* columns every record must have */
    uint8_t count;              /* required + optional */
    /* Initialise the app's (static) instance `slot` (0..CO_APP_INSTANCES-1) on `port` with `source` (both
     * copied); sends boot-up. CO_ERR_ARGUMENT for a slot out of range. */
    int (*init)(uint8_t slot, const co_port *port, const co_app_source *source, uint8_t node_id);
    co_node *(*node)(uint8_t slot); /* instance `slot`'s node (slot < CO_APP_INSTANCES) */
} co_app;

extern const co_app co_app_seat;
extern const co_app co_app_oarlock;
extern const co_app co_app_stretcher;
extern const co_app co_app_oarangle;
extern const co_app co_app_boat;
extern const co_app co_app_hr;

#endif /* ORAC_CO_APP_H */
