/*
 * bxCAN driver (STM32F405 CAN1, RM0090 chapter 32), register level, no HAL.
 *
 * - Bit timing from the APB1 clock (42 MHz on the reference board): 14 time
 *   quanta per bit, sample point at 12/14 (85.7 %), SJW 1 tq; 1000, 500, 250
 *   and 125 kbit/s.
 * - Acceptance filters: the node's COB-IDs (co_node_rx_ids) in 16-bit
 *   identifier-list banks, four identifiers per bank, all to FIFO 0; nothing
 *   else reaches the CPU.
 * - Transmit: the three mailboxes in request order (TXFP), then a software
 *   queue of BXCAN_TX_QUEUE frames drained by the mailbox-empty interrupt, so
 *   frames leave in the order they were sent.
 * - Receive: the FIFO 0 interrupt reads every pending frame, latches the 1 MHz
 *   timer for each (the SYNC instant of the node), and queues it for the main
 *   loop (BXCAN_RX_QUEUE); a full FIFO that lost a frame (FOVR) and a full
 *   software queue are counted.
 * - Errors: TEC/REC, error warning/passive and bus-off from ESR; bus-off
 *   recovery by software (ABOM = 0): after BXCAN_BUS_OFF_HOLD_US the driver
 *   requests initialisation and leaves it, and the controller rejoins after
 *   128 x 11 recessive bits (RM0090 32.7.6).
 *
 * The interrupt handlers and the main-loop functions share single-producer /
 * single-consumer queues; bxcan_send takes a short critical section.
 */
#ifndef ORAC_BXCAN_H
#define ORAC_BXCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "co_types.h"

#define BXCAN_RX_QUEUE 32u /* power of two */
#define BXCAN_TX_QUEUE 16u /* power of two */
#define BXCAN_MAILBOXES 3u
#define BXCAN_FILTER_IDS (4u * 14u) /* CAN1's 14 banks in 16-bit list mode */
#define BXCAN_BUS_OFF_HOLD_US 100000u
#define BXCAN_ERR_TIMEOUT CO_ERR_DEVICE_STATE /* the controller did not acknowledge a mode change */
#define BXCAN_INIT_WAIT 100000u /* polls of MSR.INAK before giving up */

typedef struct bxcan_rx_entry {
    co_frame frame;
    co_time_us rx_time_us;
} bxcan_rx_entry;

typedef struct bxcan_counters {
    uint32_t rx_frames;
    uint32_t rx_rejected;       /* extended or remote frames (the filters should pass none) */
    uint32_t rx_fifo_overruns;  /* FOVR0: the hardware FIFO lost a frame */
    uint32_t rx_queue_overruns; /* the software queue was full: frame dropped */
    uint32_t tx_frames;         /* handed to a mailbox */
    uint32_t tx_queue_full;     /* bxcan_send refused (CO_ERR_TX_FULL) */
    uint32_t tx_errors;         /* TERR: a mailbox's transmission failed */
    uint32_t error_warning;     /* EWGF rising edges */
    uint32_t error_passive;     /* EPVF rising edges */
    uint32_t bus_off;           /* BOFF rising edges */
    uint32_t recoveries;        /* bus-off recoveries requested */
} bxcan_counters;

typedef enum bxcan_state {
    BXCAN_ERROR_ACTIVE = 0,
    BXCAN_ERROR_WARNING = 1, /* TEC or REC >= 96 */
    BXCAN_ERROR_PASSIVE = 2, /* TEC or REC > 127 */
    BXCAN_BUS_OFF = 3        /* TEC > 255 */
} bxcan_state;

typedef struct bxcan {
    uint32_t base;
    co_time_us (*now_us)(void); /* the 1 MHz timer, read in the receive interrupt */
    bxcan_rx_entry rx[BXCAN_RX_QUEUE];
    volatile uint32_t rx_head; /* written by the RX interrupt */
    volatile uint32_t rx_tail; /* written by the main loop */
    co_frame tx[BXCAN_TX_QUEUE];
    volatile uint32_t tx_head; /* written by bxcan_send */
    volatile uint32_t tx_tail; /* written by the TX interrupt */
    volatile bool bus_off;
    uint32_t bus_off_us; /* time spent off the bus so far */
    uint32_t last_esr;
    bxcan_counters counters;
} bxcan;

/*
 * Reset and configure the controller at `base` (CAN1_BASE): bit rate
 * `kbit_s` from an APB1 clock of `apb1_hz`, filters for ids[0..count-1]
 * (11-bit), interrupts enabled in the peripheral (the NVIC is the board's).
 * Leaves it in normal mode. CO_OK, CO_ERR_ARGUMENT (bit rate not reachable,
 * too many ids) or BXCAN_ERR_TIMEOUT (the controller did not acknowledge).
 */
int bxcan_init(bxcan *can, uint32_t base, uint32_t apb1_hz, uint16_t kbit_s, const uint16_t *ids, size_t count,
               co_time_us (*now_us)(void));

/* Program the acceptance filters (the controller may stay in normal mode). */
int bxcan_set_filters(bxcan *can, const uint16_t *ids, size_t count);

/* Queue one frame (co_port.can_send). CO_OK or CO_ERR_TX_FULL (counted); CO_ERR_ARGUMENT for a bad frame. */
int bxcan_send(bxcan *can, const co_frame *frame);

/* The oldest received frame and its latched time; false when none. */
bool bxcan_receive(bxcan *can, co_frame *frame, co_time_us *rx_time_us);

/* Interrupt handlers: CAN1_RX0, CAN1_TX, CAN1_SCE. */
void bxcan_rx0_isr(bxcan *can);
void bxcan_tx_isr(bxcan *can);
void bxcan_sce_isr(bxcan *can);

/* Main loop: error state from ESR, bus-off recovery after the hold time. */
void bxcan_poll(bxcan *can, uint32_t elapsed_us);

bxcan_state bxcan_error_state(const bxcan *can, uint8_t *tec, uint8_t *rec);

#endif /* ORAC_BXCAN_H */
