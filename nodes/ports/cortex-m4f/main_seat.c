/*
 * Seat node firmware for the Cortex-M4F stub board: the same portable seat
 * application as on the host, driven by SysTick time. No encoder driver yet:
 * every sample is flagged sensor_absent.
 */
#include "port_m4f.h"
#include "seat_app.h"

static seat_app app;

int main(void)
{
    port_m4f_init();
    co_port port = port_m4f_interface();
    seat_inputs inputs = {.context = NULL, .read_encoder = NULL};
    (void)seat_app_init(&app, &port, &inputs, OD_SEAT_DEFAULT_NODE_ID);
    co_time_us last_us = port_m4f_now_us();
    for (;;) {
        co_time_us now_us = port_m4f_now_us();
        uint32_t next_us;
        co_node_process(&app.node, (uint32_t)(now_us - last_us), &next_us);
        last_us = now_us;
        __asm volatile("wfi"); /* SysTick (and, on a real board, CAN RX) wakes us */
    }
}
