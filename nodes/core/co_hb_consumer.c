#include "co_hb_consumer.h"

#include <string.h>

void co_hb_consumer_init(co_hb_consumer *consumer, const uint32_t *entries)
{
    memset(consumer, 0, sizeof *consumer);
    consumer->entries = entries;
}

static uint16_t time_ms(uint32_t entry)
{
    return (uint16_t)entry;
}

uint8_t co_hb_consumer_node(const co_hb_consumer *consumer, uint8_t slot)
{
    uint32_t entry = consumer->entries[slot];
    uint8_t node = (uint8_t)(entry >> 16);
    return ((time_ms(entry) != 0u) && (node >= 1u) && (node <= 127u)) ? node : 0u;
}

int co_hb_consumer_receive(co_hb_consumer *consumer, const co_frame *frame, bool *found)
{
    *found = false;
    if (frame->length != 1u) {
        return -1;
    }
    uint8_t node = (uint8_t)(frame->id - 0x700u);
    for (uint8_t slot = 0; slot < CO_HEARTBEAT_CONSUMERS; slot++) {
        if ((co_hb_consumer_node(consumer, slot) != node) || (node == 0u)) {
            continue;
        }
        uint8_t bit = (uint8_t)(1u << slot);
        consumer->state[slot] = frame->data[0];
        consumer->remaining_us[slot] = (uint32_t)time_ms(consumer->entries[slot]) * 1000u;
        consumer->monitoring |= bit;
        if ((consumer->lost & bit) != 0u) {
            consumer->lost &= (uint8_t)~bit;
            *found = true;
        }
        return slot;
    }
    return -1;
}

uint8_t co_hb_consumer_process(co_hb_consumer *consumer, uint32_t elapsed_us, uint32_t *next_us)
{
    uint8_t lost_now = 0;
    for (uint8_t slot = 0; slot < CO_HEARTBEAT_CONSUMERS; slot++) {
        uint8_t bit = (uint8_t)(1u << slot);
        if ((consumer->monitoring & bit) == 0u) {
            continue;
        }
        if (co_hb_consumer_node(consumer, slot) == 0u) {
            consumer->monitoring &= (uint8_t)~bit; /* the entry was disabled */
            consumer->lost &= (uint8_t)~bit;
            continue;
        }
        if (elapsed_us >= consumer->remaining_us[slot]) {
            consumer->monitoring &= (uint8_t)~bit;
            consumer->lost |= bit;
            lost_now |= bit;
            continue;
        }
        consumer->remaining_us[slot] -= elapsed_us;
        if ((next_us != NULL) && (consumer->remaining_us[slot] < *next_us)) {
            *next_us = consumer->remaining_us[slot];
        }
    }
    return lost_now;
}

bool co_hb_consumer_conflicts(const co_hb_consumer *consumer, uint8_t sub, uint32_t value)
{
    uint8_t node = (uint8_t)(value >> 16);
    if ((time_ms(value) == 0u) || (node == 0u)) {
        return false;
    }
    for (uint8_t slot = 0; slot < CO_HEARTBEAT_CONSUMERS; slot++) {
        if (((uint8_t)(slot + 1u) != sub) && (co_hb_consumer_node(consumer, slot) == node)) {
            return true;
        }
    }
    return false;
}

int co_hb_consumer_check_write(const co_hb_consumer *consumer, uint8_t sub, uint32_t value)
{
    return co_hb_consumer_conflicts(consumer, sub, value) ? CO_ERR_INCOMPATIBLE : CO_OK;
}
