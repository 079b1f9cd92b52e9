/*
 * The emulated CAN controller's receive time stamp (the emulator port only; the board's bxCAN latches its
 * own). The SLCAN bridge stamps each frame line with the time its SocketCAN socket received the frame
 * (slcan.h), in its clock; this turns that into the image's timer (TIM2, 1 MHz).
 *
 * Both clocks run at real time (QEMU's virtual clock without -icount is the host's monotonic clock; User-
 * Mode Linux's clocks derive from the host's), so local = bridge + offset, with the offset constant up to
 * drift. Each stamped line (a frame, or a "z" clock line) is a sample, taken when its first character
 * reaches the USART: sample = local_first_char - bridge = offset + the line's transit (bridge write, UML's
 * serial line, the host's relay, QEMU's chardev), which varies and is never negative. The estimate is the
 * minimum of the samples (NTP's minimum filter): it moves down at once to a lower sample and rises by at
 * most LINE_CLOCK_RISE_DIVISOR's rate (5 ppm) between samples, to follow a drift of either clock. A line
 * that waited behind another (or a frame that waited in the bridge's socket) gives a high sample, which the
 * minimum ignores. Its stamp = bridge + estimate: the frame's SocketCAN reception carried into the image's
 * clock, late by the line's minimum transit (the same for every frame, so it cancels between two stamps),
 * and never later than the line's first character (the estimate is at most this line's own sample).
 * Arithmetic is modulo 2^32 (both times are 32-bit microsecond counts): a wrap of either is no event.
 */
#ifndef ORAC_LINE_CLOCK_H
#define ORAC_LINE_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

#define LINE_CLOCK_RISE_DIVISOR 200000u /* the estimate rises 1 us per 200000 us of local time: 5 ppm */
/* Settled: at least LINE_CLOCK_SETTLE_SAMPLES samples, the last LINE_CLOCK_SETTLE_STEADY of which lowered the
 * estimate by no more than LINE_CLOCK_SETTLE_US each. */
#define LINE_CLOCK_SETTLE_SAMPLES 6u
#define LINE_CLOCK_SETTLE_STEADY 4u
#define LINE_CLOCK_SETTLE_US 10u

typedef struct line_clock {
    bool valid;         /* a sample has been taken */
    uint32_t offset_us; /* local - bridge estimate (offset + minimum transit), modulo 2^32 */
    uint32_t risen_to;  /* local time up to which the rise has been applied */
    uint32_t samples;
    uint32_t steady;    /* consecutive samples that lowered the estimate by LINE_CLOCK_SETTLE_US or less */
} line_clock;

void line_clock_init(line_clock *clock);
/* One stamped line whose first character reached the image at `local_us` (the timer's low 32 bits), stamped
 * `bridge_us` by the bridge: updates the estimate, and returns how long before local_us the stamp stands
 * (>= 0: the stamp is local_us minus the returned value). */
uint32_t line_clock_sample(line_clock *clock, uint32_t local_us, uint32_t bridge_us);
/* Whether the estimate has stopped falling (see LINE_CLOCK_SETTLE_SAMPLES). */
bool line_clock_settled(const line_clock *clock);

#endif /* ORAC_LINE_CLOCK_H */
