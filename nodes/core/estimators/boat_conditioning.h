/*
 * ORAC estimators: boat-node conditioning (Williams 2001, §5.3, eq. 5.32-5.33).
 *
 * Surge acceleration from a 3-axis accelerometer (boat frame: x bow, y port,
 * z up; the sensor reads specific force, +g upward at rest) with the static
 * tilt θ of the mount removed:
 *
 *     f = lsb × code − offset               (per axis, m/s²)
 *     a_surge = f_x cos θ − f_z sin θ       (θ: bow-up tilt of the sensor's x axis)
 *
 * θ is either configured (tilt time constant 0) or estimated as
 * atan2(f̄_x, f̄_z) from low-passed f_x, f_z (two cascaded first-order
 * stages of τ/2 each; running means until τ has passed): over whole strokes the boat's mean surge acceleration
 * is ~0, so the mean specific force is gravity seen through the tilt. The
 * dynamic pitch of the hull (±0.1° at the stroke rate) cannot be separated
 * without a gyroscope and stays in the output as an acceleration error
 * g sin(pitch − θ) (≈ 0.02 m/s²); the gateway's fusion estimates what is
 * left as an accelerometer bias.
 *
 * Faults: an axis at its rail (|code| ≥ 32767) or all three axes unchanged
 * for `stuck_samples` samples makes the sample an accelerometer fault: the
 * surge acceleration is 0, flagged, and the tilt estimate is not updated.
 *
 * Impeller (eq. 5.33): distance = c × (pulses − pulses at start). The pulse
 * interval is tracked in samples (an exponential mean over the pulses seen);
 * a gap since the last pulse beyond 1.5 × that interval (and at least 3
 * samples) flags a suspected missing pulse, a gap beyond `maximum_gap_s`
 * flags a stopped impeller. A count that goes backwards is taken as a
 * counter reset: the distance holds, counting restarts from the new value.
 *
 * All arithmetic in double (a few dozen operations per sample); no heap.
 * Memory: sizeof(bc_state) ≈ 120 bytes.
 */
#ifndef ORAC_BOAT_CONDITIONING_H
#define ORAC_BOAT_CONDITIONING_H

#include <stdbool.h>
#include <stdint.h>

enum bc_result {
    BC_OK = 0,
    BC_ERR_ARGUMENT = -1 /* NULL, NaN or out-of-range setting */
};

/* status bits of bc_output.flags (the same meaning as boat.toml [flags.boat_status]) */
#define BC_ACCEL_FAULT (1u << 0)
#define BC_IMPELLER_STOPPED (1u << 1)
#define BC_PULSE_MISSING (1u << 2)
#define BC_TILT_SETTLING (1u << 3)

typedef struct bc_settings {
    double impeller_m_per_pulse;      /* c of eq. 5.33, > 0 */
    double accelerometer_lsb_m_per_s2;/* per code, > 0 */
    double accelerometer_offset_m_per_s2[3];
    double tilt_time_constant_s;      /* >= 0; 0 = use mounting_tilt_rad */
    double mounting_tilt_rad;
    double maximum_gap_s;             /* > 0 */
    uint32_t stuck_samples;           /* >= 2 */
    double sample_period_s;           /* > 0 */
} bc_settings;

typedef struct bc_output {
    double surge_acceleration_m_per_s2;
    double distance_m;
    double tilt_rad;
    unsigned flags;
} bc_output;

typedef struct bc_state {
    bc_settings settings;
    bool configured;
    bool started;
    double stage_fx, stage_fz;        /* first low-pass stage of the specific force */
    double mean_fx, mean_fz;          /* second stage: the mean that gives the tilt */
    double tilt_rad;
    double settled_s;                 /* time averaged so far */
    int32_t last_codes[3];
    uint32_t unchanged_samples;
    int32_t pulse_origin;             /* pulses at the start (or at a counter reset) */
    double distance_origin_m;         /* distance at that point */
    int32_t last_pulses;
    uint32_t samples_since_pulse;
    double mean_interval_samples;     /* 0 until two pulses were seen */
    bool seen_pulse;
} bc_state;

/* Check and copy the settings, reset. BC_OK or BC_ERR_ARGUMENT (then unconfigured). Cost: O(1). */
int bc_configure(bc_state *state, const bc_settings *settings);

/* Forget the history (tilt average, pulse origin); the next update starts again. */
void bc_reset(bc_state *state);

/*
 * One sample: the three accelerometer codes and the cumulative pulse count
 * latched at this SYNC. Writes *output (zeros when unconfigured).
 * Cost: ~40 floating-point operations, one atan2 and one sqrt.
 */
void bc_update(bc_state *state, const int32_t acc_codes[3], int32_t pulses, bc_output *output);

#endif /* ORAC_BOAT_CONDITIONING_H */
