/*
 * The thesis's differentiator test (Williams 2001, §5.2.2, Fig. 5.19-5.20) on
 * the C filter: d(t) = 10 sin t + sin 1.5t sampled at 100 Hz for 60 s, plus
 * white Gaussian noise of variance 0.01; ω = 1 rad/s, ζ = 0.01, R = 1e-5,
 * Q = 0.05. Compares the RMS errors of velocity and acceleration from the
 * Kalman filter and from central differences of the noisy measurement.
 * Also checks the matrix exponential and Van Loan discretisation against
 * closed forms.
 */
#include <math.h>
#include <stdint.h>

#include "estimators/kalman_differentiator.h"
#include "test.h"

#define RATE_HZ 100.0
#define DURATION_S 60.0
#define SAMPLES 6000
/* The filter starts at rest (v = a = 0) while the truth moves at 11.5 m/s;
 * the first 5 s (500 samples) of transient are left out of the RMS. */
#define SKIP_SAMPLES 500

/* splitmix64: small, seeded, reproducible on every platform */
#ifndef TEST_SEED
#define TEST_SEED 0x0DAC2001u
#endif
static uint64_t rng_state = TEST_SEED;
static uint64_t next_random(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double uniform_open(void) /* (0, 1] */
{
    return ((double)(next_random() >> 11) + 1.0) / 9007199254740992.0;
}
static double gaussian(void) /* Box-Muller */
{
    static const double two_pi = 6.283185307179586;
    return sqrt(-2.0 * log(uniform_open())) * cos(two_pi * uniform_open());
}

static double z[SAMPLES], truth_v[SAMPLES], truth_a[SAMPLES];

static void test_matrix_exponential(void)
{
    /* e^{[[0, t], [-t, 0]]} = [[cos t, sin t], [-sin t, cos t]], with t large enough to need squaring */
    double t = 7.0;
    double m[4] = {0.0, t, -t, 0.0};
    double e[4];
    kd_matrix_exponential(2, m, e);
    CHECK(fabs(e[0] - cos(t)) < 1e-12);
    CHECK(fabs(e[1] - sin(t)) < 1e-12);
    CHECK(fabs(e[2] + sin(t)) < 1e-12);
    CHECK(fabs(e[3] - cos(t)) < 1e-12);
}

static void test_discretisation(void)
{
    /* With ω → small the chain is nearly a pure integrator: Φ[0][3] ≈ T³/6, Qd[0][0] ≈ Q T⁷/252 */
    kd_filter filter;
    kd_settings settings = {1e-6, 0.0, 2.0, 1e-6, 0.5, 0, 0};
    CHECK(kd_configure(&filter, &settings) == KD_OK);
    double T = 0.5;
    CHECK(fabs(filter.Phi[0][3] - (T * T * T / 6.0)) < 1e-12);
    CHECK(fabs(filter.Qd[0][0] - (2.0 * pow(T, 7.0) / 252.0)) < 1e-12);
    CHECK(fabs(filter.Qd[3][3] - (2.0 * T)) < 1e-12);
    CHECK(fabs(filter.Qd[2][3] - (2.0 * T * T / 2.0)) < 1e-12);
    /* bad settings are refused */
    settings.sample_period_s = 0.0;
    CHECK(kd_configure(&filter, &settings) == KD_ERR_ARGUMENT);
    settings.sample_period_s = NAN;
    CHECK(kd_configure(&filter, &settings) == KD_ERR_ARGUMENT);
    kd_estimate estimate;
    kd_update(&filter, 1.0, &estimate);
    CHECK(estimate.position_m == 0.0); /* unconfigured filter outputs zeros */
}

static void test_thesis_differentiator(int steady_state_gain)
{
    double T = 1.0 / RATE_HZ;
    for (int k = 0; k < SAMPLES; k++) {
        double t = k * T;
        z[k] = (10.0 * sin(t)) + sin(1.5 * t) + (0.1 * gaussian()); /* σ = 0.1, variance 0.01 */
        truth_v[k] = (10.0 * cos(t)) + (1.5 * cos(1.5 * t));
        truth_a[k] = (-10.0 * sin(t)) - (2.25 * sin(1.5 * t));
    }
    kd_filter filter;
    kd_settings settings = {1.0, 0.01, 0.05, 1e-5, T, steady_state_gain, 0};
    CHECK(kd_configure(&filter, &settings) == KD_OK);
    double kalman_v2 = 0.0, kalman_a2 = 0.0, difference_v2 = 0.0, difference_a2 = 0.0;
    int counted = 0;
    for (int k = 0; k < SAMPLES; k++) {
        kd_estimate estimate;
        kd_update(&filter, z[k], &estimate);
        if ((k < SKIP_SAMPLES) || (k + 1 >= SAMPLES)) {
            continue;
        }
        double v_difference = (z[k + 1] - z[k - 1]) / (2.0 * T);
        double a_difference = (z[k + 1] - (2.0 * z[k]) + z[k - 1]) / (T * T);
        kalman_v2 += pow(estimate.velocity_m_per_s - truth_v[k], 2.0);
        kalman_a2 += pow(estimate.acceleration_m_per_s2 - truth_a[k], 2.0);
        difference_v2 += pow(v_difference - truth_v[k], 2.0);
        difference_a2 += pow(a_difference - truth_a[k], 2.0);
        counted++;
    }
    double kalman_v = sqrt(kalman_v2 / counted), kalman_a = sqrt(kalman_a2 / counted);
    double difference_v = sqrt(difference_v2 / counted), difference_a = sqrt(difference_a2 / counted);
    printf("[%s mode] ", steady_state_gain ? "steady-state gain (float)" : "full covariance (double)");
    printf("thesis differentiator test: 100 Hz, 60 s, noise variance 0.01, w=1 zeta=0.01 R=1e-5 Q=0.05,\n"
           "  RMS over samples %d..%d (first %.1f s of transient skipped)\n",
           SKIP_SAMPLES, SAMPLES - 2, SKIP_SAMPLES / RATE_HZ);
    printf("  velocity     RMS error: Kalman %.4g m/s,    central difference %.4g m/s,    ratio %.1f\n", kalman_v,
           difference_v, difference_v / kalman_v);
    printf("  acceleration RMS error: Kalman %.4g m/s^2,  second difference  %.4g m/s^2,  ratio %.1f\n", kalman_a,
           difference_a, difference_a / kalman_a);
    /* Bounds: central differences amplify the noise by sqrt(2)/(2T) = 70.7 (velocity, 7.07 m/s)
     * and sqrt(6)/T^2 = 24 495 (acceleration, 2449 m/s^2). The filter's errors are dominated by
     * lag behind the 1 and 1.5 rad/s truth: measured 0.22-0.24 m/s and 0.88-0.98 m/s^2 over six
     * seeds, ratios 29-33 and 2540-2750. We require at least 10x and 1000x: a third of the
     * measured ratios, so a broken gain or discretisation fails but no plausible seed does. */
    CHECK(difference_v / kalman_v >= 10.0);
    CHECK(difference_a / kalman_a >= 1000.0);
}

/* The steady-state gain is the fixed point of the full filter's gain: after the
 * transient both modes give the same estimate (to float rounding), and the
 * lag-1 smoothed output equals the full filter's later estimate's RTS step. */
static void test_steady_state_matches_full(void)
{
    double T = 0.01;
    kd_settings full_settings = {4.0, 1e-4, 1e6, 1e-9, T, 0, 1};
    kd_settings steady_settings = {4.0, 1e-4, 1e6, 1e-9, T, 1, 1};
    kd_filter full, steady;
    CHECK(kd_configure(&full, &full_settings) == KD_OK);
    CHECK(kd_configure(&steady, &steady_settings) == KD_OK);
    double worst_v = 0.0, worst_a = 0.0, worst_lag_a = 0.0;
    for (int k = 0; k < 3000; k++) {
        double t = k * T;
        /* a seat-like stroke: 0.3 m amplitude at 34 spm, quantised to 0.1 mm */
        double position = 0.5 + (0.3 * sin(3.56 * t)) + (0.05 * sin(7.12 * t));
        double zq = floor(position / 1e-4) * 1e-4;
        kd_estimate ef, es;
        kd_update(&full, zq, &ef);
        kd_update(&steady, zq, &es);
        if (k >= 1000) {
            worst_v = fmax(worst_v, fabs(ef.velocity_m_per_s - es.velocity_m_per_s));
            worst_a = fmax(worst_a, fabs(ef.acceleration_m_per_s2 - es.acceleration_m_per_s2));
            worst_lag_a = fmax(worst_lag_a, fabs(ef.lagged_acceleration_m_per_s2 - es.lagged_acceleration_m_per_s2));
        }
    }
    printf("steady-state vs full filter after 10 s: worst |dv| %.3g m/s, |da| %.3g m/s^2, lagged |da| %.3g m/s^2\n",
           worst_v, worst_a, worst_lag_a);
    /* Bounds: float keeps 24 bits; positions are relative to the first sample (|x| < 0.5 m, ulp 3e-8 m);
     * the gain amplifies a position ulp to velocity by ~K[1] ≈ 10/s and to acceleration by ~K[2] ≈ 100/s²
     * per step and it accumulates through Φ over ~10 steps: ~1e-5 m/s and ~1e-3 m/s² after rounding,
     * which is 0.01 % and 0.1 % of a seat's 2 m/s and 10 m/s^2; the full filter's P has converged to P∞
     * to better than 1e-6 relative after 10 s (1000 samples against a settling time of ~50). */
    CHECK(worst_v < 1e-4);
    CHECK(worst_a < 1e-2);
    CHECK(worst_lag_a < 1e-2);
    /* invalid modes are refused */
    steady_settings.smoother_lag = 2;
    CHECK(kd_configure(&steady, &steady_settings) == KD_ERR_ARGUMENT);
}

int main(void)
{
    test_matrix_exponential();
    test_discretisation();
    test_thesis_differentiator(0);
    test_thesis_differentiator(1);
    test_steady_state_matches_full();
    return test_result("test_kalman_differentiator");
}
