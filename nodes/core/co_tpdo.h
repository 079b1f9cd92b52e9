/*
 * ORAC CANopen core: transmit PDOs (CiA 301 §7.2.2; 0x1800+n-1, 0x1A00+n-1).
 *
 * Transmission types:
 *   0        acyclic synchronous: at the next SYNC after the application
 *            asked for it (co_node_tpdo_request)
 *   1..240   synchronous: at every Nth SYNC, counted from entering
 *            OPERATIONAL or, with a SYNC start value (sub 6) and a SYNC
 *            counter (0x1019 > 1), from the SYNC whose counter equals it
 *   254, 255 event-driven: when the application asks for it and when the
 *            event timer (sub 5, ms) expires, never sooner than the inhibit
 *            time (sub 3, 100 us) after the previous transmission
 * Synchronous TPDOs are built and sent inside the SYNC reception (after the
 * application's on_sync sampled), so the latency is the stack's own, not a
 * timer tick. COB-ID bit 31 set = not valid (not sent).
 */
#ifndef ORAC_CO_TPDO_H
#define ORAC_CO_TPDO_H

#include "co_pdo.h"

typedef struct co_tpdo {
    co_pdo_communication *communication;
    co_pdo_mapping *mapping;
    co_pdo_map map;
    uint32_t inhibit_us;   /* left of the inhibit time */
    uint32_t event_us;     /* left of the event timer */
    uint8_t sync_count;    /* SYNCs since the last transmission */
    bool valid;            /* COB-ID valid and mapping resolved */
    bool requested;        /* the application asked for a transmission */
    bool waiting_start;    /* the SYNC start value has not been seen yet */
} co_tpdo;

/* Bind to the parameters in the communication area. Cost: O(1). */
void co_tpdo_init(co_tpdo *tpdo, co_pdo_communication *communication, co_pdo_mapping *mapping);

/*
 * Resolve the mapping and restart the counters and timers (at reset, on
 * entering OPERATIONAL and after an SDO write to the PDO's parameters).
 * Returns CO_OK, or the co_pdo_resolve error (the PDO is then silent).
 */
int co_tpdo_configure(co_tpdo *tpdo, const co_od *od, uint8_t sync_counter_overflow);

/* Build the frame from the current values of the mapped entries. Cost: O(mapped bytes). */
void co_tpdo_build(const co_tpdo *tpdo, const co_od *od, co_frame *frame);

/*
 * Count one SYNC (counter 0 when the SYNC had none). Returns true and fills
 * *frame when this TPDO is due now. Call while OPERATIONAL only. Cost: O(1)
 * plus co_tpdo_build when due.
 */
bool co_tpdo_sync(co_tpdo *tpdo, const co_od *od, uint8_t counter, co_frame *frame);

/*
 * Advance the inhibit and event timers of an event-driven TPDO by elapsed_us.
 * Returns true and fills *frame when it is due; lowers *next_us to when it
 * needs to run again. Cost: O(1) plus co_tpdo_build when due.
 */
bool co_tpdo_process(co_tpdo *tpdo, const co_od *od, uint32_t elapsed_us, uint32_t *next_us, co_frame *frame);

#endif /* ORAC_CO_TPDO_H */
