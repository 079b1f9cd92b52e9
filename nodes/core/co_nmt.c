#include "co_nmt.h"

int co_nmt_init(co_nmt *nmt, uint8_t node_id)
{
    if ((nmt == NULL) || (node_id < 1u) || (node_id > 127u)) {
        return CO_ERR_ARGUMENT;
    }
    nmt->state = CO_NMT_INITIALISING;
    nmt->node_id = node_id;
    return CO_OK;
}

int co_nmt_receive(co_nmt *nmt, const co_frame *frame, co_nmt_event *event)
{
    if ((nmt == NULL) || (frame == NULL) || (event == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    *event = CO_NMT_EVENT_NONE;
    if (frame->length != 2u) {
        return CO_ERR_FRAME;
    }
    uint8_t target = frame->data[1];
    if ((target != 0u) && (target != nmt->node_id)) {
        return CO_OK;
    }
    co_nmt_state next = nmt->state;
    switch (frame->data[0]) {
    case CO_NMT_START:
        next = CO_NMT_OPERATIONAL;
        break;
    case CO_NMT_STOP:
        next = CO_NMT_STOPPED;
        break;
    case CO_NMT_ENTER_PRE_OPERATIONAL:
        next = CO_NMT_PRE_OPERATIONAL;
        break;
    case CO_NMT_RESET_NODE:
        *event = CO_NMT_EVENT_RESET_NODE;
        return CO_OK;
    case CO_NMT_RESET_COMMUNICATION:
        *event = CO_NMT_EVENT_RESET_COMMUNICATION;
        return CO_OK;
    default:
        return CO_OK;
    }
    if (next != nmt->state) {
        nmt->state = next;
        *event = CO_NMT_EVENT_STATE_CHANGED;
    }
    return CO_OK;
}

co_frame co_nmt_bootup_frame(const co_nmt *nmt)
{
    co_frame frame = {0};
    frame.id = (uint16_t)(CO_NMT_BOOTUP_COB_BASE + nmt->node_id);
    frame.length = 1;
    frame.data[0] = (uint8_t)CO_NMT_INITIALISING;
    return frame;
}
