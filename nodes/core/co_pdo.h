/*
 * ORAC CANopen core: what RPDOs and TPDOs share (CiA 301 §7.2.2): the
 * mapping (0x1600+n-1 / 0x1A00+n-1) resolved to dictionary entries, and the
 * rules for SDO writes to PDO parameters, including the dynamic mapping
 * procedure (CiA 301 §7.5.2.36, the sequence python-canopen's pdo.save() uses):
 *   1. COB-ID sub 1 with bit 31 set (PDO not valid)
 *   2. transmission type, inhibit time, event timer, SYNC start value
 *   3. mapping sub 0 = 0 (mapping disabled)
 *   4. mapping sub 1..n = index << 16 | sub << 8 | bits
 *   5. mapping sub 0 = n (checked: every object mappable, total <= 64 bits)
 *   6. COB-ID with bit 31 clear
 * Mapping writes while the PDO is valid, or sub 1..8 while sub 0 != 0, are
 * refused with 0x06010000 (as CANopenNode does).
 */
#ifndef ORAC_CO_PDO_H
#define ORAC_CO_PDO_H

#include "co_od.h"

#define CO_PDO_COB_ID_INVALID_BIT 0x80000000u
#define CO_PDO_COB_ID_NO_RTR_BIT 0x40000000u
#define CO_PDO_COB_ID_RESERVED_BITS 0x3FFFF800u /* bit 29 (29-bit frame) and bits 11..28 */

/* A mapping resolved to entry positions (2 bytes each instead of a pointer). */
typedef struct co_pdo_map {
    uint16_t entry[CO_PDO_MAX_MAPPED]; /* positions (co_od_entry_at) */
    uint8_t count;
    uint8_t length;                    /* bytes */
} co_pdo_map;

/*
 * Check one mapping word: the object exists, is PDO-mappable, is readable
 * (TPDO) or writable (RPDO), and the mapped length equals its size in bits.
 * Returns CO_OK (setting *entry when not NULL) or CO_ERR_OD_NOT_MAPPABLE.
 */
int co_pdo_check_object(const co_od *od, uint32_t word, bool receive, const co_od_entry **entry);

/*
 * Resolve the first `count` words of `mapping` into *map. Returns CO_OK,
 * CO_ERR_OD_VALUE_HIGH (count > 8), CO_ERR_OD_NOT_MAPPABLE or CO_ERR_PDO_LENGTH
 * (total over 8 bytes); *map is empty on failure. Cost: O(count log n).
 */
int co_pdo_resolve(const co_od *od, const co_pdo_mapping *mapping, uint8_t count, bool receive, co_pdo_map *map);

/* True when the COB-ID's bit 31 is clear. */
bool co_pdo_cob_id_valid(uint32_t cob_id);

/*
 * Judge an SDO write of `value` to sub `sub` of a PDO's communication
 * parameter (is_mapping false) or mapping parameter (true). Returns CO_OK or
 * the negative co_result whose abort code the SDO server sends.
 */
int co_pdo_validate(const co_od *od, const co_pdo_communication *communication, const co_pdo_mapping *mapping,
                    bool receive, bool is_mapping, uint8_t sub, uint32_t value);

#endif /* ORAC_CO_PDO_H */
