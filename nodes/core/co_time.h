/*
 * ORAC CANopen core: TIME consumer (CiA 301 §7.2.6, 0x1012) and the high
 * resolution time stamp (0x1013, µs).
 *
 * 0x1012 bit 31 set: consume TIME frames (6 bytes: ms after midnight in
 * bits 0..27, days since 1984-01-01); bit 30 (produce) is refused.
 * 0x1013 runs on the port's receive clock: its value at a frame's reception
 * is the frame's rx_time_us (low 32 bits) plus an offset. Writing it (SDO or
 * RPDO) sets the offset so it reads the written value at that frame; reading
 * it over SDO gives its value at the request; at each SYNC it is latched to
 * the SYNC's reception, so a TPDO mapping 0x1013 carries the sample instant.
 */
#ifndef ORAC_CO_TIME_H
#define ORAC_CO_TIME_H

#include "co_comm.h"

#define CO_TIME_CONSUMER_BIT 0x80000000u
#define CO_TIME_PRODUCER_BIT 0x40000000u

typedef struct co_time {
    co_communication *communication;
    co_time_us rx_time_us;      /* reception of the last TIME frame */
    uint32_t offset_us;         /* 0x1013 = (uint32_t)rx time + offset */
    uint32_t ms_after_midnight; /* of the last TIME frame */
    uint16_t days;              /* since 1984-01-01 */
    bool received;
} co_time;

void co_time_init(co_time *time, co_communication *communication);

/* True when `id` is the TIME identifier and this node consumes TIME. */
bool co_time_matches(const co_time *time, uint16_t id);

/* Keep a TIME frame. CO_OK, or CO_ERR_FRAME unless it has 6 bytes. */
int co_time_receive(co_time *time, const co_frame *frame, co_time_us rx_time_us);

/* Set 0x1013 to its value at `at_us` (port receive clock). */
void co_time_latch(co_time *time, co_time_us at_us);

/* 0x1013 was written at `at_us`: make it run on from the written value. */
void co_time_written(co_time *time, co_time_us at_us);

/* The write rule of 0x1012 (CiA 301 7.5.2.14): a TIME consumer only (bit 30 "produce" refused), an
 * 11-bit identifier. CO_OK for any other index. */
int co_time_check_write(uint16_t index, uint32_t value);

#endif /* ORAC_CO_TIME_H */
