/*
 * ORAC Cortex-M4F port (stub board).
 *
 * Time: SysTick at 1 kHz from the core clock; microseconds are derived from
 * the tick count plus the SysTick down-counter (architectural registers).
 * CAN: STUB. This port links and sizes the firmware; it does not drive a CAN
 * peripheral yet. port_m4f_can_send() drops frames (counted), and nothing
 * calls co_node_receive(). The board port for a real part (bxCAN/FDCAN, with
 * the SYNC timestamp latched in the RX interrupt) replaces these functions.
 */
#ifndef ORAC_PORT_M4F_H
#define ORAC_PORT_M4F_H

#include "port.h"

#define PORT_M4F_CORE_CLOCK_HZ 16000000u /* reset-default HSI of STM32F4 parts */

void port_m4f_init(void);
co_time_us port_m4f_now_us(void);
co_port port_m4f_interface(void);
/* STUB: the next received frame (1) or none (0); a board port drains its RX queue here. */
int port_m4f_receive(co_frame *frame);

#endif /* ORAC_PORT_M4F_H */
