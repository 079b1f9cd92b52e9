#include "co_pdo.h"

#include <string.h>

bool co_pdo_cob_id_valid(uint32_t cob_id)
{
    return (cob_id & CO_PDO_COB_ID_INVALID_BIT) == 0u;
}

int co_pdo_check_object(const co_od *od, uint32_t word, bool receive, const co_od_entry **entry)
{
    const co_od_entry *found = NULL;
    uint8_t bits = (uint8_t)word;
    if (co_od_find(od, (uint16_t)(word >> 16), (uint8_t)(word >> 8), &found) != CO_OK) {
        return CO_ERR_OD_NOT_MAPPABLE;
    }
    uint8_t access = receive ? CO_OD_WRITABLE : CO_OD_READABLE;
    if (((found->attributes & CO_OD_PDO_MAPPABLE) == 0u) || ((found->attributes & access) == 0u) ||
        (found->size > 8u) || ((uint32_t)found->size * 8u != bits)) {
        return CO_ERR_OD_NOT_MAPPABLE;
    }
    if (entry != NULL) {
        *entry = found;
    }
    return CO_OK;
}

int co_pdo_resolve(const co_od *od, const co_pdo_mapping *mapping, uint8_t count, bool receive, co_pdo_map *map)
{
    memset(map, 0, sizeof *map);
    if (count > CO_PDO_MAX_MAPPED) {
        return CO_ERR_OD_VALUE_HIGH;
    }
    co_pdo_map resolved;
    memset(&resolved, 0, sizeof resolved);
    for (uint8_t i = 0; i < count; i++) {
        const co_od_entry *entry = NULL;
        int result = co_pdo_check_object(od, mapping->object[i], receive, &entry);
        if (result != CO_OK) {
            return result;
        }
        if ((resolved.length + entry->size) > 8u) {
            return CO_ERR_PDO_LENGTH;
        }
        resolved.entry[i] = co_od_position(od, entry);
        resolved.length = (uint8_t)(resolved.length + entry->size);
    }
    resolved.count = count;
    *map = resolved;
    return CO_OK;
}

static bool transmission_type_valid(uint32_t type)
{
    /* 0..240 synchronous, 254/255 event-driven; 241..251 reserved, 252/253 RTR (not served) */
    return (type <= 240u) || (type == 254u) || (type == 255u);
}

int co_pdo_validate(const co_od *od, const co_pdo_communication *communication, const co_pdo_mapping *mapping,
                    bool receive, bool is_mapping, uint8_t sub, uint32_t value)
{
    bool valid = co_pdo_cob_id_valid(communication->cob_id);
    if (is_mapping) {
        if (valid) {
            return CO_ERR_UNSUPPORTED;
        }
        if (sub == 0u) {
            co_pdo_map map;
            return co_pdo_resolve(od, mapping, (uint8_t)value, receive, &map);
        }
        if (mapping->count != 0u) {
            return CO_ERR_UNSUPPORTED;
        }
        return ((value == 0u) || (co_pdo_check_object(od, value, receive, NULL) == CO_OK)) ? CO_OK
                                                                                          : CO_ERR_OD_NOT_MAPPABLE;
    }
    switch (sub) {
    case 1u:
        if ((value & CO_PDO_COB_ID_RESERVED_BITS) != 0u) {
            return CO_ERR_OD_VALUE_INVALID;
        }
        /* CiA 301 §7.5.2.35: the identifier may change only while the PDO is not valid */
        if (valid && co_pdo_cob_id_valid(value) && ((value & 0x7FFu) != (communication->cob_id & 0x7FFu))) {
            return CO_ERR_OD_VALUE_INVALID;
        }
        if (co_pdo_cob_id_valid(value) && (((value & 0x7FFu) == 0u) || ((value & 0x7FFu) > 0x7FFu))) {
            return CO_ERR_OD_VALUE_INVALID;
        }
        return CO_OK;
    case 2u:
        return transmission_type_valid(value) ? CO_OK : CO_ERR_OD_VALUE_INVALID;
    case 3u:
    case 6u:
        /* inhibit time and SYNC start value may change only while the PDO is not valid */
        return (valid && !receive) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    default:
        return CO_OK;
    }
}
