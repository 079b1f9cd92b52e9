/*
 * ORAC estimators: anti-alias low-pass for a bridge channel (the filter the
 * thesis's oarlock lacked, Williams 2001 §2.6: "clearly not suitable as an
 * anti-aliasing filter when the sampling frequency is only 25 Hz").
 *
 * A second-order Butterworth low-pass, designed by the bilinear transform with
 * the cutoff pre-warped, so that its -3 dB point is exactly at the configured
 * cutoff for the configured input rate (as scipy.signal.butter(2, fc/(fs/2))):
 *
 *     K = tan(π fc / fs),  n = 1 / (1 + √2 K + K²)
 *     b0 = b2 = K² n,  b1 = 2 b0,  a1 = 2 (K² − 1) n,  a2 = (1 − √2 K + K²) n
 *     y[k] = b0 x[k] + b1 x[k−1] + b2 x[k−2] − a1 y[k−1] − a2 y[k−2]
 *
 * run in transposed direct form II. fs is the rate at which the ADC delivers
 * samples: the SYNC rate times the oversampling (ADC samples per SYNC). On
 * an MCU the bridge ADC runs oversampled and this filter runs on every ADC
 * sample, its output taken at SYNC, which is where it actually prevents
 * aliasing; the host port delivers one sample per SYNC, where it limits noise
 * only. The nodes' default cutoff is 0.4 × the SYNC rate (the passband edge of
 * a conventional decimator): rowing force lies below 4.5 Hz (§2.6), and the
 * filter's low-frequency group delay √2/(2π fc) (5.6 ms at 40 Hz) is what the
 * cutoff trades against attenuation.
 *
 * The first sample after a reset initialises the state to the steady state of
 * a constant input equal to it, so there is no start-up transient.
 * A cutoff of 0 configures a pass-through.
 *
 * Memory: sizeof(aa_filter) = 7 doubles + flags, no heap. Cost per sample:
 * 5 multiply-adds (double; ~0.5 k cycles soft-double on Cortex-M4F).
 */
#ifndef ORAC_ANTIALIAS_H
#define ORAC_ANTIALIAS_H

#include <stdbool.h>

enum aa_result {
    AA_OK = 0,
    AA_ERR_ARGUMENT = -1 /* NULL, NaN, rate <= 0, cutoff < 0 or cutoff >= rate / 2 */
};

typedef struct aa_filter {
    double b0, b1, b2, a1, a2; /* normalised coefficients (a0 = 1) */
    double s1, s2;             /* transposed direct form II state */
    bool configured;
    bool pass_through;         /* cutoff 0 */
    bool initialised;          /* the state holds history */
} aa_filter;

/*
 * Design the filter for input rate sample_rate_hz and cutoff_hz, and reset it.
 * Fails with AA_ERR_ARGUMENT (filter left unconfigured: aa_process returns
 * its input unchanged and reports false). Cost: one tan(). Memory: none.
 */
int aa_configure(aa_filter *filter, double sample_rate_hz, double cutoff_hz);

/* Forget the history: the next sample initialises the state. */
void aa_reset(aa_filter *filter);

/*
 * Filter one input sample and return the output. Returns x unchanged when the
 * filter is unconfigured or a pass-through, or when x is not finite (the state
 * is then reset, so one bad sample cannot poison later ones).
 */
double aa_process(aa_filter *filter, double x);

#endif /* ORAC_ANTIALIAS_H */
