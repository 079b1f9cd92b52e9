/*
 * ORAC oarlock node: the signal chain of one oarlock, without CANopen
 * (portable; used by the node application and by the offline tool that checks
 * it against the numpy reference).
 *
 * Per SYNC: the bridge ADC codes taken since the previous SYNC (1 on the host,
 * `ADC samples per SYNC` on an MCU with an oversampling ADC) are checked for
 * the rails, converted to volts and low-pass filtered (estimators/antialias.h,
 * designed for SYNC rate × samples per SYNC); the last filtered value is the
 * sample. Pin force by the positive root of the quadratic calibration
 * (estimators/quadratic_force.h). A tare, when requested, collects its
 * window from the unfiltered volts of the following samples and replaces C0.
 * The sweep potentiometer (optional) is (code − zero) × LSB + offset, degrees.
 */
#ifndef ORAC_OARLOCK_CHANNEL_H
#define ORAC_OARLOCK_CHANNEL_H

#include <stdbool.h>
#include <stdint.h>

#include "estimators/antialias.h"
#include "estimators/quadratic_force.h"

#define OARLOCK_ADC_SAMPLES_MAX 32
#define OARLOCK_CODE_MAX 8388607   /* 24-bit ADC positive rail, 2^23 - 1 */
#define OARLOCK_CODE_MIN (-8388608) /* negative rail */

/* Status bits, equal to protocol/nodes/oarlock.toml [flags.oarlock_status]. */
#define OARLOCK_SENSOR_ABSENT (1u << 0)
#define OARLOCK_SATURATED (1u << 1)
#define OARLOCK_OUT_OF_RANGE (1u << 2)
#define OARLOCK_EXTRAPOLATED (1u << 3)
#define OARLOCK_TARING (1u << 4)
#define OARLOCK_TARE_REFUSED (1u << 5)
#define OARLOCK_SWEEP_ABSENT (1u << 6)
#define OARLOCK_NOT_CALIBRATED (1u << 7)

/* Flags under which the pin force is not a measurement. */
#define OARLOCK_FORCE_INVALID (OARLOCK_SENSOR_ABSENT | OARLOCK_SATURATED | OARLOCK_OUT_OF_RANGE | OARLOCK_NOT_CALIBRATED)

typedef struct oarlock_settings {
    qf_calibration calibration;
    double bridge_lsb_v;          /* volts per ADC code */
    double sample_period_s;       /* nominal SYNC period */
    uint32_t adc_samples_per_sync;/* 1..OARLOCK_ADC_SAMPLES_MAX */
    double cutoff_hz;             /* anti-alias cutoff; 0 = none */
    double force_min_n;           /* valid force range */
    double force_max_n;
    bool sweep_enabled;
    double sweep_lsb_deg;
    double sweep_zero_code;
    double sweep_offset_deg;
    uint32_t tare_window_samples;
    double tare_max_offset_n;
    double tare_max_variation_n;
} oarlock_settings;

typedef struct oarlock_input {
    const int32_t *bridge_codes;  /* codes since the previous SYNC, oldest first */
    uint32_t bridge_count;        /* 0 = no reading this sample */
    bool sweep_present;
    int32_t sweep_code;
} oarlock_input;

typedef struct oarlock_output {
    double pin_force_n;  /* 0 when invalid */
    double sweep_deg;    /* 0 when absent */
    double volts;        /* filtered bridge voltage of the sample */
    int32_t bridge_code; /* last raw code */
    uint8_t status;      /* OARLOCK_* bits */
    uint8_t tare_state;  /* enum qf_tare_state */
} oarlock_output;

typedef struct oarlock_channel {
    oarlock_settings settings;
    aa_filter filter;
    qf_tare tare;
    bool configured;
    bool refusal_pending; /* a tare command was refused outright: flag the next sample */
} oarlock_channel;

enum oarlock_result {
    OARLOCK_OK = 0,
    OARLOCK_ERR_CALIBRATION = -1, /* qf_check() refused C0, C1, C2, calibrated max */
    OARLOCK_ERR_SETTINGS = -2     /* period, samples per SYNC, cutoff (>= Nyquist), range or LSB invalid */
};

/*
 * Take the settings and reset the channel (filter, tare state IDLE). On
 * failure the channel is unconfigured: every sample is flagged
 * not_calibrated with no force. Cost: one tan(). Memory: none.
 */
int oarlock_channel_configure(oarlock_channel *channel, const oarlock_settings *settings);

/* Start a tare over the next tare_window_samples samples. Returns the tare state. */
int oarlock_channel_tare(oarlock_channel *channel);

/* Process one SYNC's input into *out. Cost: O(bridge_count) + one sqrt. */
void oarlock_channel_sample(oarlock_channel *channel, const oarlock_input *input, oarlock_output *out);

#endif /* ORAC_OARLOCK_CHANNEL_H */
