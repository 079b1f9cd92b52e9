#include "co_heartbeat.h"

void co_heartbeat_init(co_heartbeat *heartbeat, const uint16_t *period_ms, uint8_t node_id,
                       co_nmt_state state)
{
    heartbeat->period_ms = period_ms;
    heartbeat->active_period_ms = (period_ms != NULL) ? *period_ms : 0u;
    heartbeat->elapsed_us = 0;
    heartbeat->last_state = state;
    heartbeat->cob_id = (uint16_t)(CO_NMT_BOOTUP_COB_BASE + node_id);
}

bool co_heartbeat_process(co_heartbeat *heartbeat, co_nmt_state state, uint32_t elapsed_us,
                          uint32_t *next_us, co_frame *frame)
{
    uint16_t period_ms = (heartbeat->period_ms != NULL) ? *heartbeat->period_ms : 0u;
    if (period_ms != heartbeat->active_period_ms) {
        heartbeat->active_period_ms = period_ms;
        heartbeat->elapsed_us = 0;
        elapsed_us = 0;
    }
    if (period_ms == 0u) {
        heartbeat->last_state = state;
        return false;
    }
    uint32_t period_us = (uint32_t)period_ms * 1000u;
    bool due = false;
    if (state != heartbeat->last_state) {
        heartbeat->last_state = state;
        heartbeat->elapsed_us = 0;
        due = true;
    } else {
        heartbeat->elapsed_us = (elapsed_us > (UINT32_MAX - heartbeat->elapsed_us))
                                    ? UINT32_MAX
                                    : (heartbeat->elapsed_us + elapsed_us);
        if (heartbeat->elapsed_us >= period_us) {
            /* keep the phase when slightly late, restart when a period was missed */
            heartbeat->elapsed_us -= period_us;
            if (heartbeat->elapsed_us >= period_us) {
                heartbeat->elapsed_us = 0;
            }
            due = true;
        }
    }
    uint32_t until_next_us = period_us - heartbeat->elapsed_us;
    if ((next_us != NULL) && (until_next_us < *next_us)) {
        *next_us = until_next_us;
    }
    if (due) {
        frame->id = heartbeat->cob_id;
        frame->length = 1;
        frame->data[0] = (uint8_t)state;
    }
    return due;
}
