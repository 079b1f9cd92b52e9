#include "co_rpdo.h"

#include <string.h>

void co_rpdo_init(co_rpdo *rpdo, co_pdo_communication *communication, co_pdo_mapping *mapping)
{
    memset(rpdo, 0, sizeof *rpdo);
    rpdo->communication = communication;
    rpdo->mapping = mapping;
}

int co_rpdo_configure(co_rpdo *rpdo, const co_od *od)
{
    rpdo->valid = false;
    rpdo->buffered = false;
    rpdo->monitoring = false;
    rpdo->too_long = false;
    int result = co_pdo_resolve(od, rpdo->mapping, rpdo->mapping->count, true, &rpdo->map);
    if (result != CO_OK) {
        return result;
    }
    rpdo->valid = co_pdo_cob_id_valid(rpdo->communication->cob_id) && (rpdo->map.count > 0u);
    return CO_OK;
}

bool co_rpdo_matches(const co_rpdo *rpdo, uint16_t id)
{
    return rpdo->valid && (id == (uint16_t)(rpdo->communication->cob_id & 0x7FFu));
}

int co_rpdo_receive(co_rpdo *rpdo, const co_frame *frame, bool window_open)
{
    if (!rpdo->valid) {
        return CO_RPDO_IGNORED;
    }
    if (frame->length < rpdo->map.length) {
        return CO_ERR_FRAME;
    }
    rpdo->too_long = frame->length > rpdo->map.length;
    rpdo->monitoring = true;
    rpdo->deadline_us = (uint32_t)rpdo->communication->event_timer_ms * 1000u;
    if (rpdo->communication->transmission_type >= 254u) {
        return CO_RPDO_APPLY;
    }
    if (!window_open) {
        return CO_RPDO_IGNORED;
    }
    memcpy(rpdo->buffer, frame->data, sizeof rpdo->buffer);
    rpdo->buffered = true;
    return CO_RPDO_BUFFERED;
}

uint8_t co_rpdo_apply(const co_rpdo *rpdo, const co_od *od, const uint8_t *data)
{
    uint8_t refused = 0;
    uint8_t offset = 0;
    for (uint8_t i = 0; i < rpdo->map.count; i++) {
        const co_od_entry *entry = co_od_entry_at(od, rpdo->map.entry[i]);
        if (co_od_write(od, entry, &data[offset], entry->size) != CO_OK) {
            refused++;
        }
        offset = (uint8_t)(offset + entry->size);
    }
    return refused;
}

bool co_rpdo_sync(co_rpdo *rpdo)
{
    bool apply = rpdo->buffered;
    rpdo->buffered = false;
    return apply;
}

bool co_rpdo_process(co_rpdo *rpdo, uint32_t elapsed_us, uint32_t *next_us)
{
    if (!rpdo->valid || !rpdo->monitoring || (rpdo->communication->event_timer_ms == 0u)) {
        return false;
    }
    if (elapsed_us >= rpdo->deadline_us) {
        rpdo->monitoring = false; /* reported once; the next frame restarts monitoring */
        return true;
    }
    rpdo->deadline_us -= elapsed_us;
    if ((next_us != NULL) && (rpdo->deadline_us < *next_us)) {
        *next_us = rpdo->deadline_us;
    }
    return false;
}
