/*
 * ORAC CANopen core: EMCY producer (CiA 301 §7.2.7; 0x1014, 0x1015), error
 * register 0x1001 and pre-defined error field 0x1003.
 *
 * Errors are conditions: raising one that is already active sends nothing;
 * clearing the last active one sends the "error reset" EMCY (code 0x0000).
 * Each raise is recorded in 0x1003 (newest at sub 1, code in bits 0..15,
 * the low 16 bits of `info` in 16..31; 8 entries; writing 0 to sub 0 clears
 * it) and sets 0x1001: bit 0 while any error is active, plus the class bit
 * of its code (0x2xxx current -> bit 1, 0x3xxx voltage -> 2, 0x4xxx
 * temperature -> 3, 0x8xxx communication -> 4, 0xFFxx -> 7).
 * Frames: 0x80 + node id (0x1014; bit 31 set: recorded, not sent), 8 bytes
 * [code lo, code hi, register, info 0..3, 0]; at most one per inhibit time
 * (0x1015, 100 us), queued (CO_EMCY_QUEUE deep; overflow counted in lost).
 */
#ifndef ORAC_CO_EMCY_H
#define ORAC_CO_EMCY_H

#include "co_comm.h"

#define CO_EMCY_CONDITIONS 16u /* 0..7 the core's, 8..15 the application's */
#define CO_EMCY_QUEUE 4u

/* The core's own conditions and the CiA 301 codes it reports them with. */
enum co_emcy_condition {
    CO_EMCY_CAN_OVERRUN = 0,      /* 0x8110 a frame could not be queued for transmission */
    CO_EMCY_SYNC_LENGTH = 1,      /* 0x8240 SYNC with more than one data byte */
    CO_EMCY_RPDO_LENGTH = 2,      /* 0x8210 RPDO shorter than its mapping: not applied */
    CO_EMCY_RPDO_LENGTH_EXCEEDED = 3, /* 0x8220 RPDO longer than its mapping */
    CO_EMCY_RPDO_TIMEOUT = 4,     /* 0x8250 RPDO deadline (event timer) expired */
    CO_EMCY_HEARTBEAT = 5,        /* 0x8130 a consumed heartbeat (0x1016) stopped */
    CO_EMCY_SYNC_TIMEOUT = 6,     /* 0x8100 no SYNC for 1.5 x 0x1006 */
    CO_EMCY_CAN_BUS = 7,          /* 0x8120 CAN error passive, 0x8140 recovered from bus-off (raised by the port) */
    CO_EMCY_APPLICATION = 8       /* first condition number free for applications */
};

#define CO_EMCY_CODE_RESET 0x0000u
#define CO_EMCY_CODE_COMMUNICATION 0x8100u
#define CO_EMCY_CODE_CAN_OVERRUN 0x8110u
#define CO_EMCY_CODE_CAN_PASSIVE 0x8120u
#define CO_EMCY_CODE_HEARTBEAT 0x8130u
#define CO_EMCY_CODE_BUS_OFF_RECOVERED 0x8140u
#define CO_EMCY_CODE_PDO_LENGTH 0x8210u
#define CO_EMCY_CODE_PDO_LENGTH_EXCEEDED 0x8220u
#define CO_EMCY_CODE_SYNC_LENGTH 0x8240u
#define CO_EMCY_CODE_RPDO_TIMEOUT 0x8250u

typedef struct co_emcy {
    co_communication *communication;
    co_frame queue[CO_EMCY_QUEUE];
    uint16_t code[CO_EMCY_CONDITIONS]; /* of each active condition */
    uint16_t active;                   /* one bit per condition */
    uint32_t inhibit_us;               /* left of the inhibit time */
    uint32_t lost;                     /* EMCYs dropped because the queue was full */
    uint8_t head;
    uint8_t count;
} co_emcy;

/* Bind to the communication area; no condition active, queue empty. Cost: O(1). */
void co_emcy_init(co_emcy *emcy, co_communication *communication);

/*
 * Raise `condition` (0..15) with CiA error `code` and 32 bits of
 * manufacturer information. Returns 1 when it became active (recorded,
 * queued), 0 when it already was, CO_ERR_ARGUMENT for a bad condition.
 */
int co_emcy_raise(co_emcy *emcy, uint8_t condition, uint16_t code, uint32_t info);

/* Clear `condition`; returns 1 when it was active. Cost: O(conditions). */
int co_emcy_clear(co_emcy *emcy, uint8_t condition);

/* True while `condition` is active. */
bool co_emcy_active(const co_emcy *emcy, uint8_t condition);

/*
 * Advance the inhibit timer; when a queued EMCY may go (may_send: not
 * STOPPED), return true with *frame (identifier from 0x1014; the caller
 * sends it unless 0x1014 bit 31 is set). Lowers *next_us while frames wait.
 */
bool co_emcy_process(co_emcy *emcy, bool may_send, uint32_t elapsed_us, uint32_t *next_us, co_frame *frame);

/*
 * The write rules of the EMCY objects: 0x1003 takes only 0, which clears the history
 * (CO_WRITE_HANDLED: nothing else is stored); 0x1014 an 11-bit identifier with bit 31 "not valid"
 * and nothing else (CiA 301 7.5.2.17). CO_OK for any other index.
 */
int co_emcy_check_write(co_emcy *emcy, uint16_t index, uint32_t value);

/* Before an upload of index:sub: 0x1003 beyond its count has no data (CO_ERR_NO_DATA). */
int co_emcy_check_read(const co_emcy *emcy, uint16_t index, uint8_t sub);

#endif /* ORAC_CO_EMCY_H */
