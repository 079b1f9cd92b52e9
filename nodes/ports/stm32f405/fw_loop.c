/* The firmware main loop: see fw_loop.h. */
#include "fw_loop.h"

#include <string.h>

#include "co_leds.h"

static void update_filters(co_node *node, const fw_transport *can, uint16_t *ids, size_t *count)
{
    uint16_t now[CO_NODE_MAX_RX_IDS];
    size_t n = co_node_rx_ids(node, now, CO_NODE_MAX_RX_IDS);
    if ((n == *count) && (memcmp(now, ids, n * sizeof now[0]) == 0)) {
        return;
    }
    if ((can->set_filters == NULL) || (can->set_filters(can->context, now, n) == CO_OK)) {
        memcpy(ids, now, n * sizeof now[0]);
        *count = n;
    }
}

void fw_run(co_node *node, const fw_transport *can, const fw_board *board)
{
    uint16_t ids[CO_NODE_MAX_RX_IDS];
    size_t id_count = (size_t)-1; /* programme the filters on the first pass */
    co_time_us last = board->now_us();
    co_time_us start = last;
    uint32_t recoveries = 0;
    while ((board->running == NULL) || board->running()) {
        co_frame frame;
        co_time_us rx_time;
        while (can->receive(can->context, &frame, &rx_time)) {
            (void)co_node_receive(node, &frame, rx_time);
        }
        co_time_us now = board->now_us();
        uint32_t elapsed = (uint32_t)(now - last);
        last = now;
        uint32_t next_us = 0;
        co_node_process(node, elapsed, &next_us);
        update_filters(node, can, ids, &id_count);

        fw_can_status status = {0};
        can->poll(can->context, elapsed, &status);
        if (status.recoveries != recoveries) {
            recoveries = status.recoveries;
            (void)co_node_emcy_clear(node, CO_EMCY_CAN_BUS);
            (void)co_node_emcy_raise(node, CO_EMCY_CAN_BUS, CO_EMCY_CODE_BUS_OFF_RECOVERED, recoveries);
        } else if (status.warning && !co_emcy_active(&node->emcy, CO_EMCY_CAN_BUS)) {
            (void)co_node_emcy_raise(node, CO_EMCY_CAN_BUS, CO_EMCY_CODE_CAN_PASSIVE, 0u);
        } else if (!status.warning && !status.bus_off && co_emcy_active(&node->emcy, CO_EMCY_CAN_BUS)) {
            (void)co_node_emcy_clear(node, CO_EMCY_CAN_BUS);
        }
        if (board->leds != NULL) {
            co_leds_inputs inputs = {.state = co_node_state(node),
                                     .warning = status.warning,
                                     .heartbeat_lost = co_emcy_active(&node->emcy, CO_EMCY_HEARTBEAT),
                                     .sync_error = co_emcy_active(&node->emcy, CO_EMCY_SYNC_TIMEOUT),
                                     .bus_off = status.bus_off};
            uint32_t ms = (uint32_t)((now - start) / 1000u);
            board->leds(co_led_lit(co_leds_run_pattern(inputs.state), ms),
                        co_led_lit(co_leds_err_pattern(&inputs), ms));
        }
        if (board->kick != NULL) {
            board->kick();
        }
        board->idle(next_us);
    }
}
