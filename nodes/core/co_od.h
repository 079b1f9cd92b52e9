/*
 * ORAC CANopen core: object dictionary access (CiA 301 §7.4).
 *
 * The dictionary is a table of entries generated from protocol/nodes/<node>.toml
 * (see protocol/emit_c.py), sorted by (index, subindex). Each entry points at
 * its variable: communication parameters in the node's co_communication
 * (co_comm.h), application values in the generated RAM struct, constants
 * (sub-index 0 of records, device name strings, the diagnostic pattern) in a
 * const struct in flash. A const copy of the RAM struct holds the defaults,
 * so restoring defaults is a per-entry copy from the same offset.
 * The application reads and writes its variables directly through the typed
 * struct (e.g. od_seat.ram.seat_sample.position); the functions here are the
 * byte-level path used by SDO and PDO, with type, length and range checks.
 *
 * Values travel little-endian on the wire (CiA 301 §7.1.2); co_od_read and
 * co_od_write convert, so the core also works on a big-endian host.
 */
#ifndef ORAC_CO_OD_H
#define ORAC_CO_OD_H

#include "co_comm.h"
#include "co_types.h"

/* CiA 301 data type indices (Table 44); the generator writes these numbers. */
enum co_od_type {
    CO_OD_BOOLEAN = 0x01,
    CO_OD_INTEGER8 = 0x02,
    CO_OD_INTEGER16 = 0x03,
    CO_OD_INTEGER32 = 0x04,
    CO_OD_UNSIGNED8 = 0x05,
    CO_OD_UNSIGNED16 = 0x06,
    CO_OD_UNSIGNED32 = 0x07,
    CO_OD_REAL32 = 0x08,
    CO_OD_VISIBLE_STRING = 0x09,
    CO_OD_OCTET_STRING = 0x0A,
    CO_OD_DOMAIN = 0x0F,
    CO_OD_REAL64 = 0x11,
    CO_OD_INTEGER64 = 0x15,
    CO_OD_UNSIGNED64 = 0x1B
};

/* Attribute bits of an entry. "ro" entries may still change inside the device
 * (process data); "const" entries never change, live in flash and are never
 * restored. */
#define CO_OD_READABLE 0x01u
#define CO_OD_WRITABLE 0x02u
#define CO_OD_CONSTANT 0x04u
#define CO_OD_PDO_MAPPABLE 0x08u
#define CO_OD_NODE_ID 0x10u   /* default + node id (EDS $NODEID+...), added when defaults are restored */
#define CO_OD_STORED 0x20u    /* saved by 0x1010, restored from storage at reset */

/* Optional limits, each a pointer to a value of the entry's own C type. */
typedef struct co_od_limits {
    const void *min; /* NULL: no lower limit */
    const void *max; /* NULL: no upper limit */
} co_od_limits;

/* 12 bytes on a 32-bit MCU. */
typedef struct co_od_entry {
    uint16_t index;
    uint8_t sub;
    uint8_t type;        /* enum co_od_type */
    uint16_t size;       /* bytes: 1, 2, 4, 8, or a string's / domain's length */
    uint8_t attributes;  /* CO_OD_READABLE | ... */
    uint8_t limits;      /* 1-based index into co_od.limits, 0 = no min/max */
    void *data;          /* the variable (never written through when CO_OD_CONSTANT) */
} co_od_entry;

typedef struct co_od {
    const co_od_entry *entries; /* sorted by (index, sub) */
    uint16_t entry_count;
    const co_od_limits *limits; /* referenced by co_od_entry.limits */
    void *ram;                  /* the generated RAM struct every non-constant entry points into */
    const void *defaults;       /* a const struct of the same type holding the defaults */
    co_communication *comm;     /* the communication area inside ram */
} co_od;

/*
 * Find the entry index:sub.
 * Returns CO_OK and sets *entry, or CO_ERR_OD_NO_OBJECT when no entry has this
 * index, CO_ERR_OD_NO_SUB when the index exists without this subindex
 * (the SDO server needs the distinction for its abort codes).
 * Cost: binary search, O(log n) comparisons. Memory: none.
 */
int co_od_find(const co_od *od, uint16_t index, uint8_t sub, const co_od_entry **entry);

/* True for VISIBLE_STRING, OCTET_STRING and DOMAIN (byte arrays, no byte order). */
bool co_od_is_bytes(const co_od_entry *entry);

/*
 * Copy the entry's value, little-endian, into buffer[0..capacity).
 * Sets *length to the entry size. No access check (callers such as the SDO
 * server check CO_OD_READABLE themselves; PDOs check mappability).
 * Fails with CO_ERR_OD_LENGTH when capacity < entry size.
 * Cost: O(size). Memory: none.
 */
int co_od_read(const co_od_entry *entry, uint8_t *buffer, size_t capacity, size_t *length);

/*
 * Decode `length` little-endian bytes and store them in the entry after
 * checking: length == entry size (CO_ERR_OD_LENGTH), NaN for reals and values
 * other than 0/1 for BOOLEAN (CO_ERR_OD_VALUE_INVALID), and the entry's limits
 * (CO_ERR_OD_VALUE_HIGH / CO_ERR_OD_VALUE_LOW). The entry is unchanged on
 * failure. No access check (the SDO server checks CO_OD_WRITABLE).
 * Cost: O(size). Memory: 8 bytes of stack.
 */
int co_od_write(const co_od *od, const co_od_entry *entry, const uint8_t *data, size_t length);

/*
 * Restore the defaults of every non-const entry with first_index <= index <=
 * last_index (0x1000-0x1FFF: reset communication; 0x2000-0x9FFF: reset
 * application), adding node_id to CO_OD_NODE_ID entries.
 * Cost: O(entries). Memory: none.
 */
void co_od_restore_defaults(const co_od *od, uint16_t first_index, uint16_t last_index, uint8_t node_id);

/* Position of `entry` in od->entries (entry must come from od). Cost: O(1). */
uint16_t co_od_position(const co_od *od, const co_od_entry *entry);

#endif /* ORAC_CO_OD_H */
