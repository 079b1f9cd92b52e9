/*
 * ORAC CANopen core: receive PDOs (CiA 301 §7.2.2; 0x1400+n-1, 0x1600+n-1).
 *
 * Transmission types 0..240 are synchronous: the last frame received in a
 * SYNC period (inside the synchronous window 0x1007, if set) is applied at
 * the next SYNC, before the application samples. 254/255 are applied at
 * once. A frame shorter than the mapping is not applied (EMCY 0x8210); a
 * longer one is applied and reported (EMCY 0x8220). The event timer (sub 5,
 * ms) is a deadline: after a first frame, none for that long raises EMCY
 * 0x8250 until the next frame arrives.
 */
#ifndef ORAC_CO_RPDO_H
#define ORAC_CO_RPDO_H

#include "co_pdo.h"

enum co_rpdo_result {
    CO_RPDO_APPLY = 1,     /* event-driven: apply now (co_rpdo_apply) */
    CO_RPDO_BUFFERED = 2,  /* synchronous: kept for the next SYNC */
    CO_RPDO_IGNORED = 3    /* synchronous frame outside the window, or PDO not valid */
};

typedef struct co_rpdo {
    co_pdo_communication *communication;
    co_pdo_mapping *mapping;
    co_pdo_map map;
    uint32_t deadline_us;  /* left until the deadline (event timer) */
    uint8_t buffer[8];
    bool valid;
    bool buffered;         /* a synchronous frame waits for SYNC */
    bool monitoring;       /* a frame was received: the deadline runs */
    bool too_long;         /* the last frame was longer than the mapping */
} co_rpdo;

void co_rpdo_init(co_rpdo *rpdo, co_pdo_communication *communication, co_pdo_mapping *mapping);

/* Resolve the mapping, drop a buffered frame, stop deadline monitoring. */
int co_rpdo_configure(co_rpdo *rpdo, const co_od *od);

/* True when `id` is this valid RPDO's identifier. */
bool co_rpdo_matches(const co_rpdo *rpdo, uint16_t id);

/*
 * Take one frame (the caller has matched the identifier). Returns a
 * co_rpdo_result, or CO_ERR_FRAME when it is shorter than the mapping.
 * window_open: false when a synchronous window has closed (frame ignored).
 * Sets rpdo->too_long when the frame is longer than the mapping.
 */
int co_rpdo_receive(co_rpdo *rpdo, const co_frame *frame, bool window_open);

/* Write the mapped bytes into their entries; returns how many values the dictionary refused. */
uint8_t co_rpdo_apply(const co_rpdo *rpdo, const co_od *od, const uint8_t *data);

/* At SYNC: true (and data in rpdo->buffer) when a buffered frame is to be applied now. */
bool co_rpdo_sync(co_rpdo *rpdo);

/* Advance the deadline. Returns true once when it expires. */
bool co_rpdo_process(co_rpdo *rpdo, uint32_t elapsed_us, uint32_t *next_us);

#endif /* ORAC_CO_RPDO_H */
