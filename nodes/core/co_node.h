/*
 * ORAC CANopen core: one CiA 301 slave node, tying the objects together.
 *
 * Usage (every port's main loop looks like this):
 *
 *     co_node node;
 *     co_node_init(&node, &od_seat_dictionary, &port, &hooks, node_id); // sends boot-up
 *     for (;;) {
 *         uint32_t next_us;
 *         co_node_process(&node, elapsed_us_since_last_call, &next_us);
 *         wait for a frame or next_us, whichever comes first;
 *         if (frame) co_node_receive(&node, &frame, rx_timestamp_us);
 *     }
 *
 * The node never reads a clock and never allocates. It is not reentrant:
 * on an MCU call receive and process from the same context (or mask the CAN
 * interrupt around process); latch the SYNC timestamp in the ISR and pass it.
 *
 * The application learns about SYNC and state changes through hooks. On a
 * SYNC in OPERATIONAL the order is: latch counter and time, call on_sync (the
 * app samples and writes its process data into the dictionary), then build
 * and send the due TPDOs, so each TPDO carries the sample of its own SYNC.
 */
#ifndef ORAC_CO_NODE_H
#define ORAC_CO_NODE_H

#include "co_heartbeat.h"
#include "co_nmt.h"
#include "co_od.h"
#include "co_sdo_server.h"
#include "co_sync.h"
#include "co_tpdo.h"
#include "port.h"

#define CO_NODE_MAX_TPDO 4u

struct co_node;

typedef struct co_node_hooks {
    void *context;
    /* SYNC received while OPERATIONAL: sample now. May be NULL. */
    void (*on_sync)(void *context, struct co_node *node, uint8_t counter, co_time_us rx_time_us);
    /* NMT state changed (also INITIALISING -> PRE_OPERATIONAL after boot-up). May be NULL. */
    void (*on_state)(void *context, struct co_node *node, co_nmt_state previous, co_nmt_state current);
    /* NMT reset node: application defaults (0x2000-0x9FFF) were restored. May be NULL. */
    void (*on_reset_application)(void *context, struct co_node *node);
} co_node_hooks;

/* Asynchronous failures, counted (they wrap at 2^32). */
typedef struct co_node_errors {
    uint32_t tx_overflow;   /* port->can_send refused a frame */
    uint32_t rx_malformed;  /* NMT/SYNC/SDO frame with an invalid length, ignored */
    uint32_t pdo_mapping;   /* a TPDO mapping could not be resolved; that PDO is silent */
} co_node_errors;

typedef struct co_node {
    const co_od *od;
    co_port port;
    co_node_hooks hooks;
    co_nmt nmt;
    co_heartbeat heartbeat;
    co_sdo_server sdo;
    co_sync sync;
    co_tpdo tpdo[CO_NODE_MAX_TPDO];
    uint8_t tpdo_count;     /* TPDO1..tpdo_count exist in the dictionary */
    co_node_errors err;
} co_node;

/*
 * Initialise the node and perform reset communication: restore 0x1000-0x1FFF
 * defaults, add node_id to the pre-defined TPDO COB-IDs (the dictionary holds
 * 0x180, 0x280, ... without node id), send the boot-up frame 0x700+id [00]
 * and enter PRE_OPERATIONAL. `port` and `hooks` are copied; `od` must outlive
 * the node. Fails with CO_ERR_ARGUMENT (NULL pointer, node_id outside 1..127,
 * port without can_send). Cost: O(entries). Memory: sizeof(co_node) (456 B
 * on 32-bit, of which 4 x 84 B TPDOs), no heap.
 */
int co_node_init(co_node *node, const co_od *od, const co_port *port, const co_node_hooks *hooks,
                 uint8_t node_id);

/*
 * Handle one received frame; rx_time_us is the reception time (only SYNC
 * uses it). Frames for other nodes or services are ignored. May send frames
 * (SDO response, TPDOs, heartbeat on state change) and call hooks.
 * Returns CO_OK (malformed frames are counted, not returned), or
 * CO_ERR_ARGUMENT. Cost: O(log entries) + O(TPDO bytes). Memory: stack only.
 */
int co_node_receive(co_node *node, const co_frame *frame, co_time_us rx_time_us);

/*
 * Advance the node's timers by elapsed_us (time since the previous call) and
 * send what is due (heartbeat). Sets *next_us to the longest the caller may
 * wait before calling again (UINT32_MAX when nothing is timed).
 * Cost: O(1). Memory: stack only.
 */
void co_node_process(co_node *node, uint32_t elapsed_us, uint32_t *next_us);

/* The current NMT state. Cost: O(1). */
co_nmt_state co_node_state(const co_node *node);

#endif /* ORAC_CO_NODE_H */
