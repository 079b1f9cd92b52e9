/*
 * A register-level model of STM32F405 bxCAN (CAN1) for host unit tests of
 * nodes/ports/stm32f405/bxcan.c. It implements what RM0090 chapter 32 says
 * the registers do, for the parts the driver uses:
 *   - modes: reset into sleep; INRQ/INAK initialisation handshake (optionally
 *     never acknowledged); BTR, FM1R/FS1R/FFA1R writable only where RM0090
 *     allows (writes elsewhere are ignored and counted as illegal);
 *   - three transmit mailboxes: TXRQ, TME, RQCP/TXOK/TERR (write 1 clears),
 *     transmission in request order (TXFP=1) or by identifier (TXFP=0),
 *     automatic retransmission; no acknowledgement on the bus raises TEC by 8;
 *   - filter banks 0-13 in list or mask mode, 16- or 32-bit scale, FIFO
 *     assignment, activation, FINIT (no reception while set);
 *   - receive FIFO 0: three messages, FMP, FULL, FOVR (RFLM=0: the newest
 *     message is overwritten), RFOM release;
 *   - error counters TEC/REC with EWGF (>= 96), EPVF (> 127) and BOFF
 *     (TEC > 255), ERRI; bus-off recovery after 128 x 11 recessive bits,
 *     automatic (ABOM=1) or after software enters and leaves initialisation.
 * Interrupt lines are reported as pending flags; the test calls the
 * driver's handlers.
 */
#ifndef ORAC_BXCAN_MODEL_H
#define ORAC_BXCAN_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#include "co_types.h"

#define MODEL_BUS_LOG 256u

typedef struct model_bus_frame {
    uint32_t id; /* 11-bit, or 29-bit when extended */
    bool extended;
    bool rtr;
    uint8_t length;
    uint8_t data[8];
} model_bus_frame;

void model_reset(uint32_t base);
/* The controller never acknowledges initialisation requests (a dead clock or bus stuck dominant). */
void model_set_stuck(bool stuck);
/* Whether another node acknowledges this controller's frames. */
void model_set_ack(bool ack);
/* Offer a frame seen on the bus; true when the filters accepted it (into FIFO 0, or lost there). */
bool model_deliver(const model_bus_frame *frame);
/* Let the bus transmit: every pending mailbox tries once in the controller's order. Returns frames sent. */
unsigned model_bus_step(void);
/* Frames this controller put on the bus, in order. */
unsigned model_sent_count(void);
const model_bus_frame *model_sent(unsigned index);
/* Set the error counters directly (as a disturbed bus would). */
void model_set_error_counters(uint32_t tec, uint32_t rec);
/* n sequences of 11 recessive bits seen on the bus (bus-off recovery needs 128). */
void model_recessive_sequences(unsigned n);
/* Interrupt lines: TX (RQCP), RX0 (FMP/FULL/FOVR), SCE (ERRI), each gated by IER. */
bool model_irq_tx(void);
bool model_irq_rx0(void);
bool model_irq_sce(void);
unsigned model_illegal_writes(void);
unsigned model_fifo_level(void);
bool model_in_init(void);
bool model_bus_off(void);

#endif /* ORAC_BXCAN_MODEL_H */
