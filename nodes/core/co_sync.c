#include "co_sync.h"

void co_sync_init(co_sync *sync, const uint32_t *cob_id)
{
    sync->cob_id = cob_id;
    sync->counter = 0;
    sync->rx_time_us = 0;
    sync->received = 0;
}

int co_sync_receive(co_sync *sync, const co_frame *frame, co_time_us rx_time_us)
{
    if ((sync->cob_id == NULL) || (frame->id != (*sync->cob_id & CO_SYNC_COB_ID_MASK))) {
        return 0;
    }
    if (frame->length > 1u) {
        return CO_ERR_FRAME;
    }
    sync->counter = (frame->length == 1u) ? frame->data[0] : 0u;
    sync->rx_time_us = rx_time_us;
    sync->received++;
    return 1;
}
