/*
 * ORAC CANopen core: SYNC consumer (CiA 301 §7.2.5, objects 0x1005, 0x1019).
 *
 * Recognises the SYNC frame by the COB-ID in 0x1005 (read at every frame, so
 * an SDO write takes effect at once), keeps its counter byte (1..240; 0 when
 * the SYNC carries no data) and latches the receive timestamp the port
 * passed in: on a real node that is a free-running µs counter read in the
 * CAN receive interrupt, on the host the kernel's SO_TIMESTAMPNS of the frame.
 * All samples of a SYNC period refer to that instant (DESIGN.md §3).
 */
#ifndef ORAC_CO_SYNC_H
#define ORAC_CO_SYNC_H

#include "co_types.h"

#define CO_SYNC_COB_ID_MASK 0x7FFu
#define CO_SYNC_GENERATE_BIT 0x40000000u /* 0x1005 bit 30: this node produces SYNC (not supported) */

typedef struct co_sync {
    const uint32_t *cob_id;    /* 0x1005 in the dictionary */
    uint8_t counter;           /* of the last SYNC, 0 if it had no data byte */
    co_time_us rx_time_us;     /* latched reception time of the last SYNC */
    uint32_t received;         /* SYNCs received since init (wraps) */
} co_sync;

/* Bind to the 0x1005 variable. Cost: O(1). */
void co_sync_init(co_sync *sync, const uint32_t *cob_id);

/*
 * If `frame` is a SYNC, latch its counter and rx_time_us and return 1; return
 * 0 if it is not a SYNC. A SYNC with a length other than 0 or 1 returns
 * CO_ERR_FRAME (CiA 301 would raise EMCY 0x8240, next milestone) and is not
 * latched. Cost: O(1). Memory: none.
 */
int co_sync_receive(co_sync *sync, const co_frame *frame, co_time_us rx_time_us);

#endif /* ORAC_CO_SYNC_H */
