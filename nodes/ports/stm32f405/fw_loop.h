/*
 * The firmware main loop shared by the board main (bxCAN) and the emulator
 * main (SLCAN over USART1): frames in with their latched receive time,
 * co_node_process with the time elapsed, the CAN acceptance filters kept to
 * co_node_rx_ids, CAN error state to EMCY (condition CO_EMCY_CAN_BUS) and to
 * the CiA 303-3 LEDs, the watchdog kicked, then sleep until an interrupt.
 */
#ifndef ORAC_FW_LOOP_H
#define ORAC_FW_LOOP_H

#include <stdbool.h>
#include <stddef.h>

#include "co_node.h"

typedef struct fw_can_status {
    bool warning;        /* error warning or passive */
    bool bus_off;
    uint32_t recoveries; /* bus-off recoveries so far */
} fw_can_status;

typedef struct fw_transport {
    void *context;
    bool (*receive)(void *context, co_frame *frame, co_time_us *rx_time_us);
    int (*set_filters)(void *context, const uint16_t *ids, size_t count); /* NULL: none */
    void (*poll)(void *context, uint32_t elapsed_us, fw_can_status *status);
} fw_transport;

typedef struct fw_board {
    co_time_us (*now_us)(void);
    void (*idle)(uint32_t next_us);      /* sleep until an interrupt, or next_us at most (the node's
                                            next timer; 0: call again at once) */
    void (*kick)(void);                  /* watchdog; NULL: none */
    void (*leds)(bool green, bool red);  /* NULL: none */
    bool (*running)(void);               /* NULL: forever */
} fw_board;

/* Run the node until board->running() says false (the board never does). */
void fw_run(co_node *node, const fw_transport *can, const fw_board *board);

#endif /* ORAC_FW_LOOP_H */
