/*
 * ORAC estimators: Kalman differentiator with an oscillatory shaping filter
 * (Williams 2001, §5.2.2, eq. 5.27-5.29).
 *
 * Estimates position d, velocity v, acceleration a and jerk α of a measured
 * position. State x = [d, v, a, α]ᵀ, continuous model (eq. 5.27):
 *
 *     ẋ = A x + B w,   A = | 0 1   0      0   |    B = |0|
 *                          | 0 0   1      0   |        |0|
 *                          | 0 0   0      1   |        |0|
 *                          | 0 0 −ω²  −2ζω    |        |1|
 *
 * i.e. ȧ = α, α̇ = −ω² a − 2ζω α + w: the acceleration is modelled as the
 * output of a lightly damped oscillator at ω (the stroke rate) driven by white
 * noise w of continuous spectral density Q ((m/s⁴)²/Hz = m²/s⁷). Measurement
 * z = C x + n, C = [1 0 0 0] (eq. 5.29), n white with variance R (m²).
 *
 * Discretisation (eq. 5.28) at the nominal sample period T from configuration,
 * never from measured time (DESIGN.md §3): Φ = e^{AT} and
 * Qd = Q ∫₀ᵀ e^{Aτ} B Bᵀ e^{Aᵀτ} dτ, both from one 8×8 matrix exponential
 * (Van Loan 1978), computed once in kd_configure().
 *
 * Precision: double. On Cortex-M4F the FPU is single precision, so doubles are
 * software-emulated (libgcc soft-double: roughly 50-100 cycles per multiply or
 * add). kd_update() does about 450 multiply-adds, i.e. roughly 30-50 k cycles,
 * ≈ 0.3 ms at 168 MHz: 3 % of a 10 ms SYNC period. float is not used because
 * the covariance recursion with R = 1e-9 m² and position in metres spans more
 * than float's 24-bit mantissa (P entries from 1e-10 to 1e+2 in one update).
 *
 * Two gain modes (kd_settings.steady_state_gain):
 *  - full (0): the covariance recursion above, in double, every sample.
 *  - steady state (1): kd_configure() iterates the Riccati recursion to its
 *    fixed point once and keeps the constant gain K∞ (and the lag-1 smoothing
 *    gain G∞); kd_update() is then x⁻ = Φx, x = x⁻ + K∞ ν in float (the M4F's
 *    FPU): ~30 multiply-adds instead of ~450. The state equations are the same;
 *    only the start-up transient differs (K∞ from the first sample on), so the
 *    estimate converges like the full filter after a few time constants. The
 *    position is held relative to the first measurement so float's 24-bit
 *    mantissa resolves 1e-6 m over a 16 m range.
 * Measured cost of each mode: benchmarks/seat.py (host ns/update; the
 * operation counts above are exact).
 *
 * Lag-1 smoothing (kd_settings.smoother_lag = 1): the fixed-lag smoother of
 * the previous sample, x̂(k−1|k) = x̂(k−1|k−1) + P(k−1|k−1) Φᵀ Cᵀ ν(k) / S(k)
 * (the RTS step with N = k, where the inverse of P⁻ cancels against K: no
 * matrix inverse). Reported in kd_estimate.lagged_*; one period late, it
 * roughly halves the acceleration error on a rower's seat (see seat_app.h).
 *
 * Memory: sizeof(kd_filter) ≈ 70 doubles + 30 floats + flags (≈ 700 bytes), no heap.
 * Not thread-safe; one instance per measured signal.
 */
#ifndef ORAC_KALMAN_DIFFERENTIATOR_H
#define ORAC_KALMAN_DIFFERENTIATOR_H

#include <stdbool.h>
#include <stdint.h>

#define KD_STATES 4

enum kd_result {
    KD_OK = 0,
    KD_ERR_ARGUMENT = -1 /* NULL, NaN, negative, or non-positive period / R */
};

typedef struct kd_settings {
    double natural_frequency_rad_per_s; /* ω > 0 */
    double damping_ratio;               /* ζ >= 0 */
    double process_noise_density;       /* Q >= 0, spectral density of w, m²/s⁷ */
    double measurement_noise_m2;        /* R > 0, variance of the position measurement */
    double sample_period_s;             /* T > 0, nominal */
    int steady_state_gain;              /* 0 = full covariance recursion, 1 = constant gain K∞ (float) */
    int smoother_lag;                   /* 0 = no smoothing, 1 = also the lag-1 smoothed previous state */
} kd_settings;

typedef struct kd_estimate {
    double position_m;
    double velocity_m_per_s;
    double acceleration_m_per_s2;
    double jerk_m_per_s3;
    double innovation_m;          /* z − d predicted (0 at the first sample) */
    double innovation_variance_m2;/* C P⁻ Cᵀ + R (R at the first sample) */
    /* lag-1 smoothed estimate of the previous sample (smoother_lag = 1; at the
     * first sample, and with smoother_lag = 0, the filtered estimate of this one) */
    double lagged_position_m;
    double lagged_velocity_m_per_s;
    double lagged_acceleration_m_per_s2;
} kd_estimate;

typedef struct kd_filter {
    double Phi[KD_STATES][KD_STATES]; /* state transition e^{AT} */
    double Qd[KD_STATES][KD_STATES];  /* discrete process noise covariance */
    double R;                         /* measurement noise variance, m² */
    double x[KD_STATES];              /* state estimate */
    double P[KD_STATES][KD_STATES];   /* estimate covariance */
    double x_previous[KD_STATES];     /* x̂(k−1|k−1), for the lag-1 smoother */
    double P_previous[KD_STATES][KD_STATES];
    /* steady-state mode */
    float Phi_f[KD_STATES][KD_STATES];
    float K_f[KD_STATES];             /* K∞ */
    float G_f[KD_STATES];             /* G∞ = P∞ Φᵀ Cᵀ / S∞ */
    float x_f[KD_STATES];             /* state, position relative to origin_m */
    double origin_m;                  /* first measurement (float mode keeps positions relative to it) */
    double steady_innovation_variance_m2; /* S∞ */
    int steady_state_gain;
    int smoother_lag;
    bool configured;
    bool initialised;                 /* x and P hold an estimate */
} kd_filter;

/*
 * Compute Φ and Qd for the settings and reset the filter (the next update
 * initialises it from its measurement). On failure (KD_ERR_ARGUMENT) the
 * filter is left unconfigured and kd_update() outputs zeros.
 * Cost: one 8×8 matrix exponential: ~20 8×8 products (~10 k multiply-adds),
 * plus one squaring per halving of ‖M‖₁ above 0.5; in steady-state mode also
 * up to 20 000 Riccati iterations (~450 multiply-adds each, stopping when K
 * changes by < 1e-12 relative; typically a few hundred); call at configuration
 * time, never per sample. Memory: ~1.6 kB of stack (three 8×8 doubles).
 * Fails with KD_ERR_ARGUMENT also when smoother_lag is not 0 or 1 or
 * steady_state_gain not 0 or 1, or when the Riccati iteration does not converge.
 */
int kd_configure(kd_filter *filter, const kd_settings *settings);

/*
 * The position the filter predicts for the next sample (Φx̂)[0], metres; the
 * last estimate's position before the first update. Lets the caller test a
 * reading against the model before it is used (encoder jumps). Cost: 4 multiply-adds.
 */
double kd_predicted_position(const kd_filter *filter);

/*
 * Forget the estimate; the next kd_update() starts again from its measurement.
 * Cost: O(1).
 */
void kd_reset(kd_filter *filter);

/*
 * Process one measured position z (metres), taken one nominal period after
 * the previous one, and write the estimate to *estimate.
 * First sample after configure/reset: x = [z, 0, 0, 0], P = P0 =
 * diag(R, 1 m²/s², 10 m²/s⁴, 100 m²/s⁶) — position as good as one
 * measurement, velocity/acceleration/jerk of a seat at rest known to within
 * about 1 m/s, 3 m/s², 10 m/s³ — and no measurement update.
 * Later samples: predict x⁻ = Φx, P⁻ = ΦPΦᵀ + Qd; gain K = P⁻Cᵀ/(CP⁻Cᵀ + R);
 * x = x⁻ + K(z − Cx⁻); P by the Joseph form (see the source).
 * Never fails; an unconfigured filter outputs zeros.
 * Cost: ~450 multiply-adds. Memory: ~300 bytes of stack.
 */
void kd_update(kd_filter *filter, double measured_position_m, kd_estimate *estimate);

/*
 * As kd_update, for a reading taken offset_s seconds after its grid instant
 * (the SYNC's wait behind a frame, kd_latch_offset): the reading is moved back
 * to the grid with the predicted motion, z − v⁻ e − a⁻ e²/2, before it is used
 * (first order in e; at 135 µs and a 3 mm/s velocity error, 0.4 µm). Φ, Qd and
 * the gain stay those of the nominal period (DESIGN.md §3). Cost: +4 multiply-adds.
 */
void kd_update_offset(kd_filter *filter, double measured_position_m, double offset_s, kd_estimate *estimate);

/*
 * The SYNC grid from the node's latched SYNC times (DESIGN.md §3: a SYNC
 * waits behind a frame already on the wire, 0-135 µs, so the sample instant
 * jitters; the node samples where it latches its µs counter). The latched
 * intervals' deviations from the nominal period are summed, d_k = L_k − L_0 − kT
 * (which also grows with the crystals' ppm); an alpha-beta tracker (gain
 * KD_LATCH_ALPHA, critically damped) follows d's level and slope: the grid's
 * constant delay and its drift. The offset of sample k is d_k minus the
 * tracker's prediction (its noise: ~3 µs for 39 µs of jitter). An interval more
 * than KD_LATCH_GUARD × T from nominal (a lost SYNC, a stall, a sandbox run
 * slower than real time) restarts the tracker, and the offset is 0, as it is at
 * the first sample. Latch times modulo KD_LATCH_MODULUS_US.
 * Numpy reference: orac/instruments/seat/reference.py latch_offsets.
 * Cost: ~10 operations. Memory: sizeof(kd_latch_tracker) (32 bytes).
 */
#define KD_LATCH_ALPHA 0.01
#define KD_LATCH_GUARD 0.25
#define KD_LATCH_MODULUS_US 0x80000000u

typedef struct kd_latch_tracker {
    double d_us;       /* sum of the intervals' deviations from the nominal period */
    double level_us;   /* tracker: the grid's offset ... */
    double slope_us;   /* ... and its drift per sample */
    uint32_t last_us;  /* the previous latch */
    bool have_last;
    bool started;
} kd_latch_tracker;

void kd_latch_reset(kd_latch_tracker *tracker);

/* The offset (s) of the sample latched at latch_us after its grid instant; period_s the nominal period. */
double kd_latch_offset(kd_latch_tracker *tracker, uint32_t latch_us, double period_s);

/*
 * e^{M} of an n×n row-major matrix (n <= 8), by scaling and squaring with a
 * degree-18 Taylor series (truncation < 1e-21 relative once ‖M/2^s‖₁ <= 0.5).
 * Exposed for the unit tests. Cost: ~18 + s n×n products. Memory: 3 n×n doubles of stack.
 */
void kd_matrix_exponential(int n, const double *m, double *result);

#endif /* ORAC_KALMAN_DIFFERENTIATOR_H */
