#include "co_time.h"

#include <string.h>

void co_time_init(co_time *time, co_communication *communication)
{
    memset(time, 0, sizeof *time);
    time->communication = communication;
}

bool co_time_matches(const co_time *time, uint16_t id)
{
    uint32_t cob_id = time->communication->time_cob_id;
    return ((cob_id & CO_TIME_CONSUMER_BIT) != 0u) && (id == (uint16_t)(cob_id & 0x7FFu));
}

int co_time_receive(co_time *time, const co_frame *frame, co_time_us rx_time_us)
{
    if (frame->length != 6u) {
        return CO_ERR_FRAME;
    }
    const uint8_t *d = frame->data;
    time->ms_after_midnight =
        ((uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) | ((uint32_t)d[3] << 24)) & 0x0FFFFFFFu;
    time->days = (uint16_t)(d[4] | ((uint16_t)d[5] << 8));
    time->rx_time_us = rx_time_us;
    time->received = true;
    return CO_OK;
}

void co_time_latch(co_time *time, co_time_us at_us)
{
    time->communication->high_resolution_timestamp_us = (uint32_t)at_us + time->offset_us;
}

void co_time_written(co_time *time, co_time_us at_us)
{
    time->offset_us = time->communication->high_resolution_timestamp_us - (uint32_t)at_us;
}

int co_time_check_write(uint16_t index, uint32_t value)
{
    if (index == 0x1012u) {
        return ((value & (CO_TIME_PRODUCER_BIT | 0x3FFFF800u)) != 0u) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    }
    return CO_OK;
}
