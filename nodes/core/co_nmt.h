/*
 * ORAC CANopen core: NMT slave state machine and boot-up (CiA 301 §7.3.2).
 *
 * States and the commands that move between them:
 *   INITIALISING --(boot-up sent)--> PRE_OPERATIONAL
 *   PRE_OPERATIONAL/STOPPED/OPERATIONAL --0x01 start--> OPERATIONAL
 *                                      --0x02 stop--> STOPPED
 *                                      --0x80 enter pre-operational--> PRE_OPERATIONAL
 *                                      --0x81 reset node / 0x82 reset communication--> (co_node resets, INITIALISING)
 * The reset commands touch every other object, so they are reported to the
 * caller (co_node) rather than executed here.
 */
#ifndef ORAC_CO_NMT_H
#define ORAC_CO_NMT_H

#include "co_types.h"

#define CO_NMT_COB_ID 0x000u
#define CO_NMT_BOOTUP_COB_BASE 0x700u /* boot-up and heartbeat share 0x700 + node id */

/* Values are the heartbeat state byte (CiA 301 Table 55). */
typedef enum co_nmt_state {
    CO_NMT_INITIALISING = 0x00,
    CO_NMT_STOPPED = 0x04,
    CO_NMT_OPERATIONAL = 0x05,
    CO_NMT_PRE_OPERATIONAL = 0x7F
} co_nmt_state;

typedef enum co_nmt_command {
    CO_NMT_START = 0x01,
    CO_NMT_STOP = 0x02,
    CO_NMT_ENTER_PRE_OPERATIONAL = 0x80,
    CO_NMT_RESET_NODE = 0x81,
    CO_NMT_RESET_COMMUNICATION = 0x82
} co_nmt_command;

/* What a received NMT frame asks of the node. */
typedef enum co_nmt_event {
    CO_NMT_EVENT_NONE = 0,          /* not for us, or no change */
    CO_NMT_EVENT_STATE_CHANGED = 1, /* co_nmt.state has changed */
    CO_NMT_EVENT_RESET_NODE = 2,
    CO_NMT_EVENT_RESET_COMMUNICATION = 3
} co_nmt_event;

typedef struct co_nmt {
    co_nmt_state state;
    uint8_t node_id; /* 1..127 */
} co_nmt;

/*
 * Start in INITIALISING with the given node id.
 * Fails with CO_ERR_ARGUMENT if node_id is outside 1..127. Cost: O(1).
 */
int co_nmt_init(co_nmt *nmt, uint8_t node_id);

/*
 * Handle a frame with COB-ID 0x000. A command addressed to this node (or to
 * all, node id 0) is applied: start/stop/enter-pre-operational change
 * nmt->state; resets are returned as events for the caller to execute.
 * Unknown command specifiers are ignored (CiA 301 defines no response).
 * Returns CO_ERR_FRAME when the frame is not 2 bytes long (caller counts it),
 * else CO_OK with *event set. Cost: O(1).
 */
int co_nmt_receive(co_nmt *nmt, const co_frame *frame, co_nmt_event *event);

/* The boot-up frame 0x700 + node id, one data byte 0x00. Cost: O(1). */
co_frame co_nmt_bootup_frame(const co_nmt *nmt);

#endif /* ORAC_CO_NMT_H */
