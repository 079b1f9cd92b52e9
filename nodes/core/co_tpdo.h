/*
 * ORAC CANopen core: synchronous transmit PDOs (CiA 301 §7.2.2,
 * communication parameter 0x1800+n-1, mapping parameter 0x1A00+n-1).
 *
 * Transmission types 1..240 are supported: the TPDO goes out at every Nth
 * SYNC, N = transmission type, counted from entering OPERATIONAL. Other types
 * (0 acyclic, 252..255 RTR/event) are refused by the SDO validation in
 * co_node and come with the event-driven PDOs of the next milestone.
 * COB-ID bit 31 set = PDO not valid (not sent).
 *
 * The mapping is resolved to entry pointers by co_tpdo_configure() (at reset
 * communication, on entering OPERATIONAL and after an SDO write to the PDO's
 * parameters), so a SYNC costs only copying the mapped bytes.
 */
#ifndef ORAC_CO_TPDO_H
#define ORAC_CO_TPDO_H

#include "co_od.h"

#define CO_TPDO_MAX_MAPPED 8u
#define CO_PDO_COB_ID_INVALID_BIT 0x80000000u

typedef struct co_tpdo {
    uint8_t number;                       /* 1..4 */
    const uint32_t *cob_id;               /* 0x1800+n-1 sub 1 */
    const uint8_t *transmission_type;     /* 0x1800+n-1 sub 2 */
    const uint8_t *mapped_count;          /* 0x1A00+n-1 sub 0 */
    const uint32_t *mapping[CO_TPDO_MAX_MAPPED]; /* 0x1A00+n-1 sub 1..8, NULL where absent */
    const co_od_entry *mapped[CO_TPDO_MAX_MAPPED]; /* resolved by co_tpdo_configure */
    uint8_t resolved_count;
    uint8_t length;                       /* bytes of the resolved mapping */
    uint8_t sync_count;                   /* SYNCs since the last transmission */
    bool mapping_valid;
} co_tpdo;

/*
 * Bind TPDO `number` (1..4) to its parameters in `od`.
 * Fails with CO_ERR_OD_NO_OBJECT when 0x1800+n-1 sub 1/2 or 0x1A00+n-1 sub 0
 * is missing or has the wrong type. Cost: O(log n) per parameter.
 */
int co_tpdo_init(co_tpdo *tpdo, const co_od *od, uint8_t number);

/*
 * Resolve the mapping (entries exist, are PDO-mappable, each mapped length
 * equals the entry's bit size, total <= 64 bits) and restart the SYNC count.
 * Returns CO_OK, or CO_ERR_PDO_MAPPING (the PDO is then not sent until a valid
 * mapping is configured). Cost: O(mapped x log n).
 */
int co_tpdo_configure(co_tpdo *tpdo, const co_od *od);

/*
 * Check a mapping of `count` objects given as 32-bit mapping words without
 * applying it (for SDO write validation). Returns CO_OK or CO_ERR_PDO_MAPPING.
 */
int co_tpdo_check_mapping(const co_od *od, const uint32_t *words, uint8_t count);

/*
 * Count one SYNC. When this TPDO is due (valid COB-ID, synchronous type, valid
 * mapping, N SYNCs counted), fill *frame from the current values of the mapped
 * entries and return 1; else return 0. Call while OPERATIONAL only.
 * Cost: O(mapped bytes). Memory: none.
 */
int co_tpdo_sync(co_tpdo *tpdo, co_frame *frame);

#endif /* ORAC_CO_TPDO_H */
