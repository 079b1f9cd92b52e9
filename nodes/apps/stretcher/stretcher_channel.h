/*
 * ORAC stretcher node: the signal chain of one foot plate, without CANopen
 * (portable; used by the node application and by the offline tool that checks
 * it against the numpy reference).
 *
 * Per SYNC: six half-bridge ADC codes, each checked for the rails, converted
 * to volts and low-pass filtered (estimators/antialias.h, one filter per
 * channel, designed for the SYNC rate); then normal force, centre of force
 * and shear by least squares (estimators/stretcher_lsq.h, eq. 3.20) with the
 * push or pull coefficient set chosen by the sense of the normal force
 * (3.9.2). Both pseudo-inverses are prepared in stretcher_channel_configure(),
 * never per sample.
 */
#ifndef ORAC_STRETCHER_CHANNEL_H
#define ORAC_STRETCHER_CHANNEL_H

#include <stdbool.h>
#include <stdint.h>

#include "estimators/antialias.h"
#include "estimators/stretcher_lsq.h"

#define STRETCHER_CODE_MAX 8388607    /* 24-bit ADC positive rail */
#define STRETCHER_CODE_MIN (-8388608) /* negative rail */
#define STRETCHER_POOR_FIT_V 0.05     /* rms channel residual above which the sample is flagged poor_fit */

/* Status bits, equal to protocol/nodes/stretcher.toml [flags.stretcher_status]. */
#define STRETCHER_SENSOR_ABSENT (1u << 0)
#define STRETCHER_SATURATED (1u << 1)
#define STRETCHER_COF_UNDEFINED (1u << 2)
#define STRETCHER_PULL (1u << 3)
#define STRETCHER_OUT_OF_RANGE (1u << 4)
#define STRETCHER_NOT_CALIBRATED (1u << 5)
#define STRETCHER_POOR_FIT (1u << 6)

/* Flags under which the forces are not measurements. */
#define STRETCHER_INVALID (STRETCHER_SENSOR_ABSENT | STRETCHER_SATURATED | STRETCHER_OUT_OF_RANGE | STRETCHER_NOT_CALIBRATED)

typedef struct stretcher_settings {
    sl_coefficients push;          /* V/N and V/(N m), eq. 3.12 */
    sl_coefficients pull;
    double offsets_v[SL_CHANNELS];
    double lsb_v;
    double sample_period_s;
    double cutoff_hz;
    double cof_threshold_n;        /* x, y reported only when |F| > this (3.7) */
    double force_range_n;          /* |F| above this is out of range */
} stretcher_settings;

typedef struct stretcher_output {
    sl_estimate estimate;          /* forces in N, x and y in m; zero when invalid */
    double volts[SL_CHANNELS];     /* filtered channel voltages */
    uint8_t status;                /* STRETCHER_* bits */
} stretcher_output;

typedef struct stretcher_channel {
    stretcher_settings settings;
    aa_filter filter[SL_CHANNELS];
    sl_set push;
    sl_set pull;
    bool configured;
} stretcher_channel;

enum stretcher_result {
    STRETCHER_OK = 0,
    STRETCHER_ERR_SINGULAR = -1,  /* neither coefficient set could be prepared (see push/pull .condition) */
    STRETCHER_ERR_SETTINGS = -2   /* period, cutoff (>= Nyquist), LSB or range invalid */
};

/*
 * Take the settings, prepare the pseudo-inverse of each set, reset the
 * filters. A singular set is not used (the other serves both senses);
 * when neither is usable, or the settings are invalid, every sample is flagged
 * not_calibrated. Cost: 2 × sl_prepare + 6 tan(). Memory: none.
 */
int stretcher_channel_configure(stretcher_channel *channel, const stretcher_settings *settings);

/* Process one SYNC's six codes (codes NULL: no reading) into *out. Cost: ~100 multiply-adds. */
void stretcher_channel_sample(stretcher_channel *channel, const int32_t codes[SL_CHANNELS], stretcher_output *out);

#endif /* ORAC_STRETCHER_CHANNEL_H */
