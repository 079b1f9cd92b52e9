/*
 * The CANopen stack alone on the Cortex-M4F stub board, for `orac bench stack-size`: one
 * co_node on the seat dictionary, no application, no estimator. Its size is what the
 * stack costs a node (code, the dictionary tables, the node's RAM).
 */
#include "od_seat.h"
#include "co_node.h"
#include "port_m4f.h"

co_node orac_stack_node;

int main(void)
{
    port_m4f_init();
    co_port port = port_m4f_interface();
    (void)co_node_init(&orac_stack_node, &od_seat_dictionary, &port, NULL, OD_SEAT_DEFAULT_NODE_ID);
    co_time_us last_us = port_m4f_now_us();
    for (;;) {
        co_time_us now_us = port_m4f_now_us();
        uint32_t next_us;
        co_node_process(&orac_stack_node, (uint32_t)(now_us - last_us), &next_us);
        last_us = now_us;
        co_frame frame; /* a real board's CAN RX interrupt fills a queue drained here */
        if (port_m4f_receive(&frame) == 1) {
            (void)co_node_receive(&orac_stack_node, &frame, now_us);
        }
        __asm volatile("wfi");
    }
}
