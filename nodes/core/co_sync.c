#include "co_sync.h"

#include <string.h>

void co_sync_init(co_sync *sync, const co_communication *communication)
{
    memset(sync, 0, sizeof *sync);
    sync->communication = communication;
}

bool co_sync_matches(const co_sync *sync, uint16_t id)
{
    return id == (uint16_t)(sync->communication->sync_cob_id & CO_SYNC_COB_ID_MASK);
}

int co_sync_receive(co_sync *sync, const co_frame *frame, co_time_us rx_time_us)
{
    if (frame->length > 1u) {
        return CO_ERR_FRAME;
    }
    sync->counter = (frame->length == 1u) ? frame->data[0] : 0u;
    sync->rx_time_us = rx_time_us;
    sync->since_us = 0;
    sync->seen = true;
    sync->received++;
    return CO_OK;
}

bool co_sync_window_open(const co_sync *sync)
{
    uint32_t window = sync->communication->synchronous_window_us;
    return (window == 0u) || (sync->since_us < window);
}

bool co_sync_process(co_sync *sync, uint32_t elapsed_us, uint32_t *next_us)
{
    uint32_t before = sync->since_us;
    sync->since_us = (elapsed_us > (UINT32_MAX - before)) ? UINT32_MAX : (before + elapsed_us);
    uint32_t period = sync->communication->communication_cycle_period_us;
    if ((period == 0u) || !sync->seen) {
        return false;
    }
    uint32_t limit = (period > (UINT32_MAX / 3u) * 2u) ? UINT32_MAX : (period + (period / 2u));
    if ((before < limit) && (sync->since_us >= limit)) {
        return true;
    }
    if ((sync->since_us < limit) && (next_us != NULL) && ((limit - sync->since_us) < *next_us)) {
        *next_us = limit - sync->since_us;
    }
    return false;
}

int co_sync_check_write(const co_sync *sync, uint16_t index, uint32_t value)
{
    if (index == 0x1005u) {
        return ((value & (CO_SYNC_GENERATE_BIT | CO_SYNC_RESERVED_BITS)) != 0u) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    }
    if (index == 0x1019u) {
        if (sync->communication->communication_cycle_period_us != 0u) {
            return CO_ERR_DEVICE_STATE;
        }
        return ((value == 1u) || (value > 240u)) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    }
    return CO_OK;
}
