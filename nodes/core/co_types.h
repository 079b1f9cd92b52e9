/*
 * ORAC CANopen core: the types every module shares.
 *
 * One error contract for the whole core: a function that can fail returns int,
 * 0 (CO_OK) on success and one of the negative named codes below on failure.
 * Failures that happen asynchronously (a frame that could not be queued, a
 * malformed frame received) are not returned to anybody; they are counted in
 * the instance that saw them (co_node.err), so they are never lost silently.
 */
#ifndef ORAC_CO_TYPES_H
#define ORAC_CO_TYPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

enum co_result {
    CO_OK = 0,
    CO_ERR_ARGUMENT = -1,        /* a NULL pointer or an out-of-range argument */
    CO_ERR_OD_NO_OBJECT = -2,    /* the index is not in the object dictionary */
    CO_ERR_OD_NO_SUB = -3,       /* the index exists, the subindex does not */
    CO_ERR_OD_READ_ONLY = -4,    /* write to a ro or const entry */
    CO_ERR_OD_WRITE_ONLY = -5,   /* read of a wo entry */
    CO_ERR_OD_LENGTH = -6,       /* data length does not match the entry's type */
    CO_ERR_OD_VALUE_HIGH = -7,   /* value above the entry's maximum */
    CO_ERR_OD_VALUE_LOW = -8,    /* value below the entry's minimum */
    CO_ERR_OD_VALUE_INVALID = -9,/* value not acceptable (NaN, reserved bits, state) */
    CO_ERR_UNSUPPORTED = -10,    /* valid request this build does not implement yet */
    CO_ERR_PDO_MAPPING = -11,    /* mapping names a missing/unmappable entry or exceeds 8 bytes */
    CO_ERR_TX_FULL = -12,        /* the port could not queue a frame */
    CO_ERR_NV = -13,             /* non-volatile storage failed or is absent */
    CO_ERR_FRAME = -14,          /* a received frame is malformed (wrong length) */
    CO_ERR_OD_NOT_MAPPABLE = -15,/* a mapping names a missing entry or one that cannot be mapped */
    CO_ERR_PDO_LENGTH = -16,     /* the mapped objects would exceed 8 bytes */
    CO_ERR_OD_LENGTH_HIGH = -17, /* more data than the entry holds (strings, domains) */
    CO_ERR_OD_LENGTH_LOW = -18,  /* less data than the entry holds (strings, domains) */
    CO_ERR_STORE_SIGNATURE = -19,/* 0x1010/0x1011 written without the "save"/"load" signature */
    CO_ERR_DEVICE_STATE = -20,   /* refused in the present state (e.g. PDO valid, 0x1006 running) */
    CO_ERR_NO_DATA = -21         /* nothing to read (e.g. 0x1003 beyond the number of errors) */
};

/* The one "general parameter incompatibility" (0x06040043) code, by its CiA name. */
#define CO_ERR_INCOMPATIBLE CO_ERR_PDO_MAPPING

/* A write hook's "accepted, and already handled: do not store the value". */
#define CO_WRITE_HANDLED 1

/* A classic CAN frame with an 11-bit identifier (CANopen CiA 301 uses no other). */
typedef struct co_frame {
    uint16_t id;      /* 11-bit COB-ID, 0x000..0x7FF */
    uint8_t length;   /* data length code, 0..8 */
    uint8_t data[8];
} co_frame;

/* Microseconds since an arbitrary, port-defined epoch (free-running counter). */
typedef uint64_t co_time_us;

#endif /* ORAC_CO_TYPES_H */
