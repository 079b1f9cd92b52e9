/*
 * ORAC CANopen core: heartbeat producer (CiA 301 §7.2.8.3.2.2, object 0x1017).
 *
 * Sends 0x700 + node id with the NMT state byte every 0x1017 ms (0 disables).
 * The period is read from the dictionary at every call, so an SDO write to
 * 0x1017 takes effect at once (the timer restarts with the new period).
 * Like CANopenNode, a heartbeat is also sent at once when the NMT state
 * changes, so a master sees the transition without waiting a full period.
 */
#ifndef ORAC_CO_HEARTBEAT_H
#define ORAC_CO_HEARTBEAT_H

#include "co_nmt.h"

typedef struct co_heartbeat {
    const uint16_t *period_ms;  /* 0x1017 in the dictionary; NULL = no heartbeat */
    uint16_t active_period_ms;  /* the period the timer is running with */
    uint32_t elapsed_us;        /* since the last heartbeat */
    co_nmt_state last_state;
    uint16_t cob_id;
} co_heartbeat;

/* Bind to the 0x1017 variable (may be NULL) and restart the timer. Cost: O(1). */
void co_heartbeat_init(co_heartbeat *heartbeat, const uint16_t *period_ms, uint8_t node_id,
                       co_nmt_state state);

/*
 * Advance the timer by elapsed_us. Returns true and fills *frame when a
 * heartbeat is due (period elapsed, or state changed). Lowers *next_us to
 * the time until the next heartbeat if that is sooner. If the caller fell
 * more than a period behind, one heartbeat is sent, not a burst.
 * Cost: O(1). Memory: none.
 */
bool co_heartbeat_process(co_heartbeat *heartbeat, co_nmt_state state, uint32_t elapsed_us,
                          uint32_t *next_us, co_frame *frame);

#endif /* ORAC_CO_HEARTBEAT_H */
