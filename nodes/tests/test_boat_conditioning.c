/*
 * The boat node's conditioning (thesis 5.3, eq. 5.33): static tilt removed
 * from the surge acceleration, distance = c × pulses, and the faults the node
 * must flag rather than hide: an accelerometer at its rail or stuck, an
 * impeller that stops, a missing pulse.
 */
#include <math.h>
#include <stdint.h>

#include "estimators/boat_conditioning.h"
#include "test.h"

#define G 9.80665
#define LSB (8.0 * G / 65536.0)
#define T 0.01

static bc_settings defaults(void)
{
    bc_settings s = {
        .impeller_m_per_pulse = 0.11,
        .accelerometer_lsb_m_per_s2 = LSB,
        .accelerometer_offset_m_per_s2 = {0.0, 0.0, 0.0},
        .tilt_time_constant_s = 20.0,
        .mounting_tilt_rad = 0.0,
        .maximum_gap_s = 0.5,
        .stuck_samples = 25,
        .sample_period_s = T,
    };
    return s;
}

static int32_t code(double f) { return (int32_t)lround(f / LSB); }

static void test_tilt_removed(void)
{
    /* sensor tilted 3° bow-up on its mount; surge a = 2 sin(3.5 t) with zero mean */
    bc_state state;
    bc_settings s = defaults();
    CHECK(bc_configure(&state, &s) == BC_OK);
    double tilt = 3.0 * 3.14159265358979 / 180.0;
    double worst = 0.0, sum2 = 0.0;
    int counted = 0;
    bool settling_seen = false, settled = false;
    for (int k = 0; k < 6000; k++) {
        double t = k * T;
        double a = 2.0 * sin(3.5 * t);
        int32_t acc[3] = {code((a * cos(tilt)) + (G * sin(tilt))), 0, code((-a * sin(tilt)) + (G * cos(tilt)))};
        bc_output out;
        bc_update(&state, acc, 0, &out);
        settling_seen = settling_seen || ((out.flags & BC_TILT_SETTLING) != 0u);
        settled = (out.flags & BC_TILT_SETTLING) == 0u;
        if (k >= 3000) {
            double e = out.surge_acceleration_m_per_s2 - a;
            worst = fmax(worst, fabs(e));
            sum2 += e * e;
            counted++;
        }
    }
    double rms = sqrt(sum2 / counted);
    printf("tilt removal: 3 deg mount, 2 m/s^2 surge: RMS error %.4f m/s^2 (worst %.4f) after 30 s;"
           " without removal it would be g sin 3deg = %.3f m/s^2\n", rms, worst, G * sin(tilt));
    /* Bound: code quantisation (LSB 1.2e-3, RMS 3.5e-4 m/s^2 per axis) plus the surge leaking through
     * the two-stage mean into the tilt, (2/(ωτ))² × 2 m/s^2 / g ≈ 1.7e-4 rad → 1.6e-3 m/s^2; a
     * single-stage mean would leak 2/(ωτ) × 2 / g rad → 0.03 m/s^2. 0.01 m/s^2 separates the two. */
    CHECK(rms < 0.01);
    CHECK(settling_seen && settled);
}

static void test_impeller_distance_and_faults(void)
{
    bc_state state;
    bc_settings s = defaults();
    CHECK(bc_configure(&state, &s) == BC_OK);
    int32_t acc[3] = {0, 0, code(G)};
    int32_t pulses = 1000; /* the counter need not start at zero */
    bc_output out;
    unsigned missing = 0, stopped = 0;
    for (int k = 0; k < 400; k++) {
        if ((k % 4 == 0) && (k != 200)) { /* one pulse every 4 samples; the one at k = 200 goes missing */
            pulses++;
        }
        acc[0] = (k % 2 == 0) ? 3 : -3; /* a live, noisy accelerometer */
        bc_update(&state, acc, pulses, &out);
        missing += (out.flags & BC_PULSE_MISSING) != 0u;
        stopped += (out.flags & BC_IMPELLER_STOPPED) != 0u;
    }
    CHECK(fabs(out.distance_m - (98.0 * 0.11)) < 1e-9); /* 98 pulses after the first reading, eq. 5.33 */
    CHECK(missing >= 1u);
    CHECK(stopped == 0u);
    /* the impeller stops: flagged after 0.5 s, distance holds */
    double held = out.distance_m;
    for (int k = 0; k < 100; k++) {
        acc[0] = (k % 2 == 0) ? 3 : -3;
        bc_update(&state, acc, pulses, &out);
    }
    CHECK((out.flags & BC_IMPELLER_STOPPED) != 0u);
    CHECK(out.distance_m == held);
    /* accelerometer at its rail: fault at once, surge 0 */
    int32_t rail[3] = {32767, 0, code(G)};
    bc_update(&state, rail, pulses + 1, &out);
    CHECK((out.flags & BC_ACCEL_FAULT) != 0u);
    CHECK(out.surge_acceleration_m_per_s2 == 0.0);
    /* stuck: identical codes for stuck_samples samples */
    int32_t stuck[3] = {100, 5, code(G)};
    unsigned faults = 0;
    for (int k = 0; k < 30; k++) {
        bc_update(&state, stuck, pulses + 2 + k, &out);
        faults += (out.flags & BC_ACCEL_FAULT) != 0u;
    }
    CHECK(faults >= 5u && faults <= 7u); /* from the 25th identical sample on */
    /* bad settings are refused */
    s.impeller_m_per_pulse = -1.0;
    CHECK(bc_configure(&state, &s) == BC_ERR_ARGUMENT);
}

int main(void)
{
    test_tilt_removed();
    test_impeller_distance_and_faults();
    return test_result("test_boat_conditioning");
}
