#include "boat_conditioning.h"

#include <math.h>
#include <string.h>

#define RAIL_CODE 32767
#define MISSING_FACTOR 1.5
#define MISSING_MIN_SAMPLES 3u
#define INTERVAL_WEIGHT 0.1 /* exponential mean over ~10 pulses */

static bool finite(double v) { return (v == v) && (v - v == 0.0); }

int bc_configure(bc_state *state, const bc_settings *settings)
{
    if ((state == NULL) || (settings == NULL)) {
        return BC_ERR_ARGUMENT;
    }
    memset(state, 0, sizeof *state);
    const bc_settings *s = settings;
    bool ok = finite(s->impeller_m_per_pulse) && (s->impeller_m_per_pulse > 0.0) &&
              finite(s->accelerometer_lsb_m_per_s2) && (s->accelerometer_lsb_m_per_s2 > 0.0) &&
              finite(s->tilt_time_constant_s) && (s->tilt_time_constant_s >= 0.0) && finite(s->mounting_tilt_rad) &&
              finite(s->maximum_gap_s) && (s->maximum_gap_s > 0.0) && (s->stuck_samples >= 2u) &&
              finite(s->sample_period_s) && (s->sample_period_s > 0.0);
    for (int i = 0; i < 3; i++) {
        ok = ok && finite(s->accelerometer_offset_m_per_s2[i]);
    }
    if (!ok) {
        return BC_ERR_ARGUMENT;
    }
    state->settings = *settings;
    state->configured = true;
    bc_reset(state);
    return BC_OK;
}

void bc_reset(bc_state *state)
{
    state->started = false;
    state->seen_pulse = false;
    state->mean_interval_samples = 0.0;
    state->samples_since_pulse = 0;
    state->unchanged_samples = 0;
    state->settled_s = 0.0;
    state->tilt_rad = state->settings.mounting_tilt_rad;
    state->distance_origin_m = 0.0;
}

static unsigned accelerometer(bc_state *state, const int32_t codes[3], bc_output *output)
{
    const bc_settings *s = &state->settings;
    unsigned flags = 0;
    bool rail = false;
    bool unchanged = state->started;
    for (int i = 0; i < 3; i++) {
        rail = rail || (codes[i] >= RAIL_CODE) || (codes[i] <= -RAIL_CODE);
        unchanged = unchanged && (codes[i] == state->last_codes[i]);
        state->last_codes[i] = codes[i];
    }
    state->unchanged_samples = unchanged ? (state->unchanged_samples + 1u) : 0u;
    if (rail || (state->unchanged_samples + 1u >= s->stuck_samples)) {
        output->surge_acceleration_m_per_s2 = 0.0;
        output->tilt_rad = state->tilt_rad;
        return BC_ACCEL_FAULT;
    }
    double fx = ((double)codes[0] * s->accelerometer_lsb_m_per_s2) - s->accelerometer_offset_m_per_s2[0];
    double fz = ((double)codes[2] * s->accelerometer_lsb_m_per_s2) - s->accelerometer_offset_m_per_s2[2];
    if (s->tilt_time_constant_s > 0.0) {
        /* running mean until one time constant has passed, then exponential */
        state->settled_s += s->sample_period_s;
        double weight = s->sample_period_s / ((state->settled_s < s->tilt_time_constant_s) ? state->settled_s
                                                                                             : s->tilt_time_constant_s);
        /* two cascaded stages of τ/2: a stroke-periodic surge (ω ≈ 3.5 rad/s) leaks through as
         * (2/(ωτ))² instead of 1/(ωτ) (8e-4 instead of 0.014 of its amplitude at τ = 20 s) */
        weight = (2.0 * weight < 1.0) ? 2.0 * weight : 1.0;
        state->stage_fx += weight * (fx - state->stage_fx);
        state->stage_fz += weight * (fz - state->stage_fz);
        state->mean_fx += weight * (state->stage_fx - state->mean_fx);
        state->mean_fz += weight * (state->stage_fz - state->mean_fz);
        state->tilt_rad = atan2(state->mean_fx, state->mean_fz);
        if (state->settled_s < s->tilt_time_constant_s) {
            flags |= BC_TILT_SETTLING;
        }
    }
    double c = cos(state->tilt_rad);
    double sn = sin(state->tilt_rad);
    output->surge_acceleration_m_per_s2 = (fx * c) - (fz * sn);
    output->tilt_rad = state->tilt_rad;
    return flags;
}

static unsigned impeller(bc_state *state, int32_t pulses, bc_output *output)
{
    const bc_settings *s = &state->settings;
    unsigned flags = 0;
    if (!state->started || (pulses < state->last_pulses)) {
        /* start, or the counter went backwards (reset): hold the distance, count from here */
        if (state->started) {
            state->distance_origin_m +=
                (double)(state->last_pulses - state->pulse_origin) * s->impeller_m_per_pulse;
        }
        state->pulse_origin = pulses;
        state->last_pulses = pulses;
        state->samples_since_pulse = 0;
    }
    int32_t new_pulses = pulses - state->last_pulses;
    state->samples_since_pulse++;
    if (new_pulses > 0) {
        double interval = (double)state->samples_since_pulse / (double)new_pulses;
        if (state->seen_pulse) {
            state->mean_interval_samples = (state->mean_interval_samples <= 0.0)
                                               ? interval
                                               : state->mean_interval_samples +
                                                     (INTERVAL_WEIGHT * (interval - state->mean_interval_samples));
        }
        state->seen_pulse = true;
        state->samples_since_pulse = 0;
    } else if (state->seen_pulse) {
        double gap_s = (double)state->samples_since_pulse * s->sample_period_s;
        if (gap_s > s->maximum_gap_s) {
            flags |= BC_IMPELLER_STOPPED;
        } else if ((state->mean_interval_samples > 0.0) && (state->samples_since_pulse >= MISSING_MIN_SAMPLES) &&
                   ((double)state->samples_since_pulse > MISSING_FACTOR * state->mean_interval_samples)) {
            flags |= BC_PULSE_MISSING;
        }
    }
    state->last_pulses = pulses;
    output->distance_m =
        state->distance_origin_m + ((double)(pulses - state->pulse_origin) * s->impeller_m_per_pulse);
    return flags;
}

void bc_update(bc_state *state, const int32_t acc_codes[3], int32_t pulses, bc_output *output)
{
    memset(output, 0, sizeof *output);
    if (!state->configured) {
        return;
    }
    unsigned flags = impeller(state, pulses, output);
    flags |= accelerometer(state, acc_codes, output);
    state->started = true;
    output->flags = flags;
}
