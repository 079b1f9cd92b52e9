#include "co_tpdo.h"

#include <string.h>

void co_tpdo_init(co_tpdo *tpdo, co_pdo_communication *communication, co_pdo_mapping *mapping)
{
    memset(tpdo, 0, sizeof *tpdo);
    tpdo->communication = communication;
    tpdo->mapping = mapping;
}

int co_tpdo_configure(co_tpdo *tpdo, const co_od *od, uint8_t sync_counter_overflow)
{
    tpdo->valid = false;
    tpdo->requested = false;
    tpdo->sync_count = 0;
    tpdo->inhibit_us = 0;
    tpdo->event_us = (uint32_t)tpdo->communication->event_timer_ms * 1000u;
    tpdo->waiting_start = (tpdo->communication->sync_start_value != 0u) && (sync_counter_overflow > 1u);
    int result = co_pdo_resolve(od, tpdo->mapping, tpdo->mapping->count, false, &tpdo->map);
    if (result != CO_OK) {
        return result;
    }
    tpdo->valid = co_pdo_cob_id_valid(tpdo->communication->cob_id);
    return CO_OK;
}

void co_tpdo_build(const co_tpdo *tpdo, const co_od *od, co_frame *frame)
{
    frame->id = (uint16_t)(tpdo->communication->cob_id & 0x7FFu);
    frame->length = tpdo->map.length;
    memset(frame->data, 0, sizeof frame->data);
    uint8_t offset = 0;
    for (uint8_t i = 0; i < tpdo->map.count; i++) {
        size_t length = 0;
        const co_od_entry *entry = co_od_entry_at(od, tpdo->map.entry[i]);
        (void)co_od_read(od, entry, &frame->data[offset], (size_t)(8u - offset), &length);
        offset = (uint8_t)(offset + length);
    }
}

bool co_tpdo_sync(co_tpdo *tpdo, const co_od *od, uint8_t counter, co_frame *frame)
{
    uint8_t type = tpdo->communication->transmission_type;
    if (!tpdo->valid || (type > 240u)) {
        return false;
    }
    if (type == 0u) {
        if (!tpdo->requested) {
            return false;
        }
        tpdo->requested = false;
    } else if (tpdo->waiting_start) {
        if (counter != tpdo->communication->sync_start_value) {
            return false;
        }
        tpdo->waiting_start = false;
        tpdo->sync_count = 0;
    } else {
        tpdo->sync_count++;
        if (tpdo->sync_count < type) {
            return false;
        }
        tpdo->sync_count = 0;
    }
    co_tpdo_build(tpdo, od, frame);
    return true;
}

static uint32_t count_down(uint32_t left, uint32_t elapsed)
{
    return (elapsed >= left) ? 0u : (left - elapsed);
}

bool co_tpdo_process(co_tpdo *tpdo, const co_od *od, uint32_t elapsed_us, uint32_t *next_us, co_frame *frame)
{
    if (!tpdo->valid || (tpdo->communication->transmission_type < 254u)) {
        return false;
    }
    uint32_t event_period_us = (uint32_t)tpdo->communication->event_timer_ms * 1000u;
    tpdo->inhibit_us = count_down(tpdo->inhibit_us, elapsed_us);
    if (event_period_us != 0u) {
        tpdo->event_us = count_down(tpdo->event_us, elapsed_us);
        if (tpdo->event_us == 0u) {
            tpdo->requested = true;
        }
    }
    bool due = tpdo->requested && (tpdo->inhibit_us == 0u);
    if (due) {
        tpdo->requested = false;
        tpdo->inhibit_us = (uint32_t)tpdo->communication->inhibit_time_100us * 100u;
        tpdo->event_us = event_period_us;
        co_tpdo_build(tpdo, od, frame);
    }
    uint32_t until = UINT32_MAX;
    if (tpdo->requested) {
        until = tpdo->inhibit_us;
    } else if (event_period_us != 0u) {
        until = (tpdo->event_us > tpdo->inhibit_us) ? tpdo->event_us : tpdo->inhibit_us;
    }
    if ((next_us != NULL) && (until < *next_us)) {
        *next_us = until;
    }
    return due;
}
