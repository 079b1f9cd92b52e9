#include "co_tpdo.h"

int co_tpdo_init(co_tpdo *tpdo, const co_od *od, uint8_t number)
{
    if ((tpdo == NULL) || (od == NULL) || (number < 1u) || (number > 4u)) {
        return CO_ERR_ARGUMENT;
    }
    uint16_t communication = (uint16_t)(0x1800u + number - 1u);
    uint16_t mapping = (uint16_t)(0x1A00u + number - 1u);
    tpdo->number = number;
    tpdo->cob_id = co_od_variable(od, communication, 1, CO_OD_UNSIGNED32);
    tpdo->transmission_type = co_od_variable(od, communication, 2, CO_OD_UNSIGNED8);
    tpdo->mapped_count = co_od_variable(od, mapping, 0, CO_OD_UNSIGNED8);
    for (uint8_t i = 0; i < CO_TPDO_MAX_MAPPED; i++) {
        tpdo->mapping[i] = co_od_variable(od, mapping, (uint8_t)(i + 1u), CO_OD_UNSIGNED32);
        tpdo->mapped[i] = NULL;
    }
    tpdo->resolved_count = 0;
    tpdo->length = 0;
    tpdo->sync_count = 0;
    tpdo->mapping_valid = false;
    if ((tpdo->cob_id == NULL) || (tpdo->transmission_type == NULL) || (tpdo->mapped_count == NULL)) {
        return CO_ERR_OD_NO_OBJECT;
    }
    return CO_OK;
}

/* Resolve one mapping word (index << 16 | sub << 8 | bits) to its entry. */
static const co_od_entry *resolve(const co_od *od, uint32_t word)
{
    const co_od_entry *entry = NULL;
    uint16_t index = (uint16_t)(word >> 16);
    uint8_t sub = (uint8_t)(word >> 8);
    uint8_t bits = (uint8_t)word;
    if ((co_od_find(od, index, sub, &entry) != CO_OK) ||
        ((entry->attributes & CO_OD_PDO_MAPPABLE) == 0u) || ((uint32_t)entry->size * 8u != bits)) {
        return NULL;
    }
    return entry;
}

int co_tpdo_check_mapping(const co_od *od, const uint32_t *words, uint8_t count)
{
    if (count > CO_TPDO_MAX_MAPPED) {
        return CO_ERR_PDO_MAPPING;
    }
    uint32_t length = 0;
    for (uint8_t i = 0; i < count; i++) {
        const co_od_entry *entry = resolve(od, words[i]);
        if (entry == NULL) {
            return CO_ERR_PDO_MAPPING;
        }
        length += entry->size;
    }
    return (length <= 8u) ? CO_OK : CO_ERR_PDO_MAPPING;
}

int co_tpdo_configure(co_tpdo *tpdo, const co_od *od)
{
    tpdo->sync_count = 0;
    tpdo->mapping_valid = false;
    tpdo->resolved_count = 0;
    tpdo->length = 0;
    uint8_t count = *tpdo->mapped_count;
    if (count > CO_TPDO_MAX_MAPPED) {
        return CO_ERR_PDO_MAPPING;
    }
    uint32_t length = 0;
    for (uint8_t i = 0; i < count; i++) {
        if (tpdo->mapping[i] == NULL) {
            return CO_ERR_PDO_MAPPING;
        }
        const co_od_entry *entry = resolve(od, *tpdo->mapping[i]);
        if ((entry == NULL) || ((length + entry->size) > 8u)) {
            return CO_ERR_PDO_MAPPING;
        }
        tpdo->mapped[i] = entry;
        length += entry->size;
    }
    tpdo->resolved_count = count;
    tpdo->length = (uint8_t)length;
    tpdo->mapping_valid = true;
    return CO_OK;
}

int co_tpdo_sync(co_tpdo *tpdo, co_frame *frame)
{
    uint8_t type = *tpdo->transmission_type;
    uint32_t cob_id = *tpdo->cob_id;
    if (!tpdo->mapping_valid || ((cob_id & CO_PDO_COB_ID_INVALID_BIT) != 0u) || (type < 1u) || (type > 240u)) {
        return 0;
    }
    tpdo->sync_count++;
    if (tpdo->sync_count < type) {
        return 0;
    }
    tpdo->sync_count = 0;
    frame->id = (uint16_t)(cob_id & 0x7FFu);
    frame->length = tpdo->length;
    uint8_t offset = 0;
    for (uint8_t i = 0; i < tpdo->resolved_count; i++) {
        size_t length = 0;
        (void)co_od_read(tpdo->mapped[i], &frame->data[offset], (size_t)(8u - offset), &length);
        offset = (uint8_t)(offset + length);
    }
    return 1;
}
