/*
 * ORAC CANopen core: heartbeat consumer (CiA 301 §7.2.8.3.2.2, 0x1016).
 *
 * Each of the 4 entries is node id << 16 | time in ms (0 in either: unused).
 * Monitoring of a node starts with its first heartbeat; when none follows
 * within the time, the node is reported lost once (co_node raises EMCY
 * 0x8130 and calls on_heartbeat), and found again with its next heartbeat.
 * Two entries with the same node id are refused (0x06040043).
 */
#ifndef ORAC_CO_HB_CONSUMER_H
#define ORAC_CO_HB_CONSUMER_H

#include "co_comm.h"

typedef struct co_hb_consumer {
    const uint32_t *entries;                      /* 0x1016 sub 1..4 */
    uint32_t remaining_us[CO_HEARTBEAT_CONSUMERS];
    uint8_t state[CO_HEARTBEAT_CONSUMERS];        /* last NMT state seen */
    uint8_t monitoring;                           /* bit per entry */
    uint8_t lost;                                 /* bit per entry */
} co_hb_consumer;

void co_hb_consumer_init(co_hb_consumer *consumer, const uint32_t *entries);

/* The node id an entry watches, 0 if unused. */
uint8_t co_hb_consumer_node(const co_hb_consumer *consumer, uint8_t slot);

/*
 * A frame 0x701..0x77F: returns the slot watching that node (0..3) or -1.
 * *found is set when that node had been lost and is back.
 */
int co_hb_consumer_receive(co_hb_consumer *consumer, const co_frame *frame, bool *found);

/* Advance the timers; returns a bit mask of the entries that were lost just now. */
uint8_t co_hb_consumer_process(co_hb_consumer *consumer, uint32_t elapsed_us, uint32_t *next_us);

/* Would writing `value` to sub `sub` make two entries watch the same node? */
bool co_hb_consumer_conflicts(const co_hb_consumer *consumer, uint8_t sub, uint32_t value);

/* The write rule of 0x1016 sub `sub`: CO_ERR_INCOMPATIBLE when the entry conflicts (as above). */
int co_hb_consumer_check_write(const co_hb_consumer *consumer, uint8_t sub, uint32_t value);

#endif /* ORAC_CO_HB_CONSUMER_H */
