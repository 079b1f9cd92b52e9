/*
 * Pulse input capture on a 32-bit general-purpose timer (TIM5 on the
 * reference board, RM0090 chapter 18): channel 1 (PA0) takes the node's
 * pulses, the heart-rate receiver's beats or the impeller's Hall switch
 * (hardware/README.md), channel 2 (PA1) a second pulse input; rising edges,
 * input filter N = 8. The interrupt reads each capture register
 * (which clears its CCxIF), counts the edge and keeps the time stamp of the
 * newest; an edge captured while the previous one was unread sets CCxOF,
 * which is counted (the edge itself is counted too: the pulse happened, its
 * time stamp is the newer one) and cleared. Read at SYNC: the edge count and
 * the age of the newest edge, the hr and boat apps' raw inputs.
 */
#ifndef ORAC_PULSE_CAPTURE_H
#define ORAC_PULSE_CAPTURE_H

#include <stdbool.h>
#include <stdint.h>

#define PULSE_CHANNELS 2u

typedef struct pulse_channel {
    volatile uint32_t edges;        /* rising edges seen since init */
    volatile uint32_t last_edge;    /* timer count at the newest edge */
    volatile bool seen;             /* at least one edge */
    volatile uint32_t overcaptures; /* CCxOF seen: an edge came before the previous capture was read */
} pulse_channel;

typedef struct pulse_capture {
    uint32_t base;
    uint8_t channels; /* bit k: channel k + 1 in use */
    pulse_channel channel[PULSE_CHANNELS];
} pulse_capture;

/* Clock the timer, count at 1 MHz from `timer_hz` (its input clock), enable the capture channels in
 * `channels` (bit 0: CH1, bit 1: CH2) on rising edges with their interrupts. Returns 0, or -1 for a
 * clock that is not a whole number of MHz or no channel. */
int pulse_capture_init(pulse_capture *pc, uint32_t base, uint32_t timer_hz, uint8_t channels);
/* The timer's interrupt handler body. */
void pulse_capture_isr(pulse_capture *pc);
/* Channel `index` (0 or 1): edges so far, and the microseconds since the newest (-1: none yet). */
void pulse_capture_read(const pulse_capture *pc, unsigned index, uint32_t *edges, int32_t *age_us);

#endif /* ORAC_PULSE_CAPTURE_H */
