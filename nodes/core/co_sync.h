/*
 * ORAC CANopen core: SYNC consumer (CiA 301 §7.2.5; 0x1005, 0x1006, 0x1007, 0x1019).
 *
 * Recognises the SYNC by the COB-ID in 0x1005 (read at every frame, so an
 * SDO write takes effect at once), keeps its counter byte (1..240; 0 when
 * the SYNC carries none) and latches the reception time the port passed in:
 * on a real node a free-running µs counter read in the CAN receive
 * interrupt, on the host the kernel's SO_TIMESTAMPNS of the frame. All
 * samples of a SYNC period refer to that instant (DESIGN.md §3), and the
 * node handles the SYNC inside the reception, not at a later timer tick.
 *
 * Both SYNC forms (no data, one counter byte) are accepted whatever 0x1019
 * says, so a master may switch; more than one byte is a length error (EMCY
 * 0x8240). 0x1006 (µs) arms a timeout: no SYNC for 1.5 periods raises EMCY
 * 0x8100. 0x1007 (µs) closes the window for synchronous RPDOs that long
 * after each SYNC. 0x1019 may change only while 0x1006 is 0 (0x08000022)
 * and must be 0 or 2..240. This node does not produce SYNC (0x1005 bit 30
 * is refused).
 */
#ifndef ORAC_CO_SYNC_H
#define ORAC_CO_SYNC_H

#include "co_comm.h"

#define CO_SYNC_COB_ID_MASK 0x7FFu
#define CO_SYNC_GENERATE_BIT 0x40000000u
#define CO_SYNC_RESERVED_BITS 0x3FFFF800u /* bit 29 (29-bit frame) and bits 11..28 */

typedef struct co_sync {
    const co_communication *communication;
    co_time_us rx_time_us;     /* latched reception time of the last SYNC */
    uint32_t since_us;         /* since the last SYNC (saturates) */
    uint32_t received;         /* SYNCs received since reset (wraps) */
    uint8_t counter;           /* of the last SYNC, 0 if it had no data byte */
    bool seen;                 /* a SYNC arrived since reset: the timeout runs */
} co_sync;

void co_sync_init(co_sync *sync, const co_communication *communication);

/* True when `id` is the SYNC identifier of 0x1005. */
bool co_sync_matches(const co_sync *sync, uint16_t id);

/*
 * Latch counter and rx_time_us of a SYNC frame (the caller matched its id).
 * Returns CO_OK, or CO_ERR_FRAME (more than 1 data byte: not latched).
 */
int co_sync_receive(co_sync *sync, const co_frame *frame, co_time_us rx_time_us);

/* False once the synchronous window (0x1007, if not 0) after the last SYNC has closed. */
bool co_sync_window_open(const co_sync *sync);

/* Advance the time since the last SYNC; true once when the 0x1006 timeout expires. */
bool co_sync_process(co_sync *sync, uint32_t elapsed_us, uint32_t *next_us);

/*
 * The write rules of the SYNC objects (SDO download of `value` into index:sub, before it is stored):
 * 0x1005 a consumer only (CiA 301 7.5.2.6: bit 30 "generate" refused) with an 11-bit identifier;
 * 0x1019 0 or 2..240, and only while 0x1006 is 0 (CiA 301 7.5.2.22). CO_OK for any other index.
 */
int co_sync_check_write(const co_sync *sync, uint16_t index, uint32_t value);

#endif /* ORAC_CO_SYNC_H */
