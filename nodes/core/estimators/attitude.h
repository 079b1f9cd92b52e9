/*
 * ORAC estimators: relative attitude of two field-sensor clusters (Williams
 * 2001, Ch. 4), for the oar attitude node: loom cluster ("U", the oar) relative
 * to the rigger cluster ("L", the boat).
 *
 * Each cluster has a 3-axis magnetometer and a 3-axis accelerometer. Per
 * sample:
 *   1. calibrated outputs (4.10.2): y = M (x − o), with M = N L diag(1/g) the
 *      gains (4.109, 4.114), Gram-Schmidt orthogonalisation (4.111, 4.116) and
 *      rotation into the enclosure frame (4.112-4.113) folded into one 3×3
 *      matrix per triad by the calibration tool (orac calibrate oarangle);
 *   2. the dynamic accelerometer weight (4.9, eq. 4.92), bounded:
 *      w_acc = w_base · min(1, 1/(c |‖acc_U‖ − ‖acc_L‖| / g)), so it is never
 *      infinite, never NaN, and never above w_base ≤ 1 = the magnetometer's;
 *   3. normalisation of every vector (steps 1-7 of 4.9);
 *   4. the weighted least-squares Rodrigues (Gibbs) vector (eq. 4.50) of the
 *      rotation relative to a reference A₀ (the previous estimate, or TRIAD at
 *      start or after a fault), so the Gibbs vector stays small, far from its
 *      singularity at 180°, where the estimator — Mortari-Markley-Singla's
 *      OLAE — reaches the Cramér-Rao bound; then composed, A = C(b) A₀, and
 *      repeated once from the new estimate (two Gauss-Newton-like steps);
 *   5. the rotation matrix by the Cayley formula, written correctly
 *      (DESIGN.md §8: eq. 4.51 as printed divides by ‖b‖):
 *      C(b) = ((1 − bᵀb) I + 2 b bᵀ + 2 [b]×) / (1 + bᵀb);
 *   6. sweep α, tilt γ, feather β (eq. 4.117-4.124), see att_angles().
 *
 * Conventions: A maps loom-cluster coordinates to rigger-cluster coordinates,
 * R = A r (eq. 4.23: (R − r) = b × (R + r)). Normal equations of (4.50) with
 * Σ = −[R + r]×, Δ = R − r: (Σ w (sᵀs I − s sᵀ)) b = Σ w 2 (r × R), s = R + r.
 *
 * Precision: float. The Cortex-M4F FPU is single precision (double would be
 * software-emulated, 10-50× slower); the unit vectors carry noise of ~1e-3
 * and float's 6e-8 resolution adds errors below 1e-6 rad, three orders under
 * the noise. The reference is kept as a unit quaternion renormalised every
 * sample, so rounding never accumulates into a non-orthogonal matrix.
 * Cost: one att_update() is two 3×3 symmetric solves, one quaternion product
 * each, and a few square roots and atan2s; instructions per update are
 * measured by `orac bench attitude` (callgrind, host build) beside a
 * Davenport q-method. Memory: sizeof(att_estimator) = 5 words; no heap.
 * Not thread-safe; one instance per oar.
 */
#ifndef ORAC_ATTITUDE_H
#define ORAC_ATTITUDE_H

#include <stdbool.h>
#include <stdint.h>

#include "orac_math.h"

#define ATT_STANDARD_GRAVITY_M_S2 9.80665f

/* Error contract: 0 ok, negative named codes. */
enum att_result {
    ATT_OK = 0,
    ATT_ERR_ARGUMENT = -1,   /* NULL pointer or a setting out of range */
    ATT_ERR_DEGENERATE = -2, /* a vector of (near) zero length or not finite: no direction */
    ATT_ERR_COLLINEAR = -3   /* the two observed directions are (near) parallel: rotation not determined */
};

/* One triad's calibration: calibrated = matrix · (reading − offset). */
typedef struct att_triad_calibration {
    om_mat3 matrix;
    om_vec3 offset;
} att_triad_calibration;

typedef struct att_settings {
    float accelerometer_base_weight;    /* w_base in (0, 1]: accelerometer weight for a quiet sample, the
                                           magnetometer's being 1; optimal ≈ (σ_mag/σ_acc)² of unit vectors */
    float accelerometer_weight_constant; /* c of eq. 4.92 per g of norm difference (thesis example 20); 0 = off */
} att_settings;

/* Calibrated observations of one sample, physical units (uT, m/s²). */
typedef struct att_observation {
    om_vec3 magnetometer_loom;
    om_vec3 accelerometer_loom;
    om_vec3 magnetometer_rigger;
    om_vec3 accelerometer_rigger;
} att_observation;

typedef struct att_estimate {
    float rotation[3][3];       /* A: loom cluster axes (columns) in the rigger cluster frame */
    float quaternion[4];        /* the same rotation, [w x y z], w ≥ 0 */
    float accelerometer_weight; /* w_acc used (eq. 4.92, bounded) */
    float residual_rad;         /* weighted RMS of |R_i − A r_i| over the two pairs (≈ angle, rad) */
    bool reset;                 /* the reference was re-initialised by TRIAD at this sample */
} att_estimate;

typedef struct att_estimator {
    float quaternion[4]; /* the previous estimate: the next sample's reference */
    bool valid;
} att_estimator;

/* y = M (x − o). Never fails; cost 9 multiply-adds. */
om_vec3 att_calibrate(const att_triad_calibration *calibration, om_vec3 reading);

/* Eq. 4.92, bounded: base · min(1, 1 / (c |norm_loom − norm_rigger| / g)). Returns a value in
 * [0, base]; 0 if an input is not finite; base if c ≤ 0 or the norms agree within g/c. */
float att_accelerometer_weight(float norm_loom, float norm_rigger, float constant_per_g, float base_weight);

/* Eq. 4.87, the two-accelerometer cancellation of the rotational term: with accelerometers 1 and 2
 * on one rigid body in line with the joint, 2 between the joint and 1 (Δ = l₁ − l₂ from 2 to 1),
 * lever_ratio = ‖l₁‖/‖Δ‖,
 * out = acc1 − (acc1 − acc2) · lever_ratio. out may alias acc1. */
void att_two_accelerometer(const float acc1[3], const float acc2[3], float lever_ratio, float out[3]);

/* Weighted least-squares Gibbs vector (eq. 4.50) of R_i = A r_i for n pairs of unit vectors.
 * ATT_ERR_COLLINEAR if the normal matrix is singular (all directions parallel), ATT_ERR_ARGUMENT
 * if n < 2 or a pointer is NULL. */
int att_olae(float rigger[][3], float loom[][3], const float weight[], int n, float gibbs[3]);

/* Cayley rotation of a Gibbs vector (DESIGN.md §8, correcting eq. 4.51). */
void att_cayley(const float gibbs[3], float rotation[3][3]);

/* TRIAD (Black 1964): rotation with A r1 = R1 exactly and A r2 in the plane of R1, R2.
 * ATT_ERR_COLLINEAR / ATT_ERR_DEGENERATE on parallel or zero vectors. */
int att_triad(const float rigger1[3], const float rigger2[3], const float loom1[3], const float loom2[3],
              float rotation[3][3]);

/* Sweep α, tilt γ, feather β (rad) of the loom cluster (Y along the loom) in the rigger frame
 * (eq. 4.117-4.124, written with atan2 instead of arccos + sign: the same angles, full range and
 * well-conditioned near 0 and 90°). α = atan2(−y₁, y₂), γ = atan2(y₃, ‖y_xy‖), β = atan2(z·x°, z·z°).
 * starboard: the rigger frame's X points sternward, so the thesis's α and β read −sweep and
 * −feather there; sweep and feather are returned in the rowing convention on both sides (catch
 * negative, feathered +90°). */
void att_angles(float rotation[3][3], bool starboard, float *sweep_rad, float *tilt_rad, float *feather_rad);

/* Forget the reference (the next update starts from TRIAD). */
void att_reset(att_estimator *estimator);

/* One sample: steps 2-5 above. On failure the estimator is reset and *estimate untouched. */
int att_update(att_estimator *estimator, const att_settings *settings, const att_observation *observation,
               att_estimate *estimate);

/*
 * Recursive attitude filter (ORAC, beyond the thesis). The loom accelerometer sits at the lever arm r
 * from the pin and reads, besides the boat's specific force f (what the rigger accelerometer reads),
 * the rotational term α × (A r) + ω × (ω × (A r)) (eq. 4.67-4.68): up to 20 m/s² in a racing stroke,
 * which no weighting (4.92) removes and which, with the field only 21.5° from the vertical, turns
 * into tens of degrees of sweep. This filter carries x = [A, ω, α] (A as a quaternion, ω and
 * α = ω̇ in the rigger frame), predicts the rotational term from its own ω and α and subtracts it:
 *   dynamics: Ȧ = [ω]× A, ω̇ = α, α̇ = w (white angular jerk, with its own density about each of the
 *   oar's three physical axes: the pin (sweep), the shaft (feather) and the horizontal normal to the
 *   shaft (tilt); see below);
 *   measurements (rigger frame, raw units, not normalised):
 *     m_r = A m_u + n_m,           f_r = A f_u − α × (A r) − ω × (ω × (A r)) + n_f;
 *   error state [δθ, δω, δα] (A = exp([δθ]×) Â), Φ = I + F T + F² T²/2 with
 *   F = [[ω]×, I, 0; 0, 0, I; 0, 0, 0] (Φ11 from this step's rotation θ = ω T + α T²/2),
 *   Q = [T⁵/20 T⁴/8 T³/6; T⁴/8 T³/3 T²/2; T³/6 T²/2 T] ⊗ (q_s z zᵀ + q_f s sᵀ + q_t t tᵀ), z the pin
 *   axis (rigger z), s the shaft's horizontal direction, t = z × s;
 *   the six scalar measurements processed one after another (R diagonal: the same as the batch
 *   update, no matrix inverse).
 * The noise settings are the per-axis σ of the differences A m_u − m_r and A f_u − … − f_r: sensor
 * noise of both clusters plus what calibration and mounting leave (≈ 0.5 uT, 0.5 m/s²).
 * Why three densities. An oar feathers fast (≈ 70 rad/s² RMS about the shaft in a racing stroke) but
 * sweeps smoothly (≈ 11 rad/s² about the pin). With one density sized for feathering, the sweep
 * acceleration is free enough to soak up accelerometer innovations (α × r at the 0.25 m lever arm),
 * and with the field 21.5° from the vertical a rotation about the field, mostly sweep, is then seen
 * by nothing else: sweep wanders by tenths of a degree. A density per axis keeps sweep stiff.
 * The lever arm as a state (x = [A, ω, α, r], r in the loom cluster frame, constant): a user knows the loom
 * cluster's position from the pin only to a tape's ±5 mm per axis, and an error δr reads as the rotational
 * term (α × (A δr) + …) across the shaft, which the field's steep inclination turns into sweep (measured on
 * simulated typical-field sessions: 5 mm ≈ 0.5-1 deg of sweep RMS). ∂h_f/∂δr = −([α]× + [ω]×²) A. The
 * components off the shaft (x, z) are excited by feathering (≈ 70 rad/s² RMS) and are observable within a
 * few strokes; the one along the shaft (y) only by sweeping (≈ 11 rad/s², six times weaker) and, free, it
 * soaks up other errors (seen: +30 mm in a 30 s session), so a user holds it (σ 0) where the tape is enough.
 * lever_arm_sigma is the prior σ per axis (the tape's tolerance); 0 holds that component at lever_arm and
 * the filter is exactly the 9-state one. The state is the correction δr to the configured lever_arm (r =
 * lever_arm + δr), 0 at a (re)start: a node that cancels the term with a second accelerometer (eq. 4.87)
 * passes lever_arm = 0 and σ = 0 on the samples it cancels, the nominal arm on the others, as before.
 * The arm is held for ATT_FILTER_LEVER_HOLD_S after each (re)start: while the rate and acceleration are
 * still unknown (the start transient, ~2 s) the lever states would absorb the start's errors (measured on
 * tuning seeds 11-18, worst oar's sweep RMS: ideal field worst 0.48 -> 0.41 deg, typical 20-40 spm worst
 * 1.96 -> 1.62 deg, against estimating from the first sample); then its covariance is σ² with no
 * correlation.
 * Started (and restarted after a fault) from att_update()'s static estimate with ω = α = 0.
 * Cost: one 12×12 covariance propagation (≈ 3.5 k multiply-adds) and six scalar updates (≈ 2 k).
 * Memory: sizeof(att_filter) ≈ 170 floats.
 */
#define ATT_FILTER_STATES 12
#define ATT_AXIS_SWEEP 0   /* the pin axis, rigger z */
#define ATT_AXIS_FEATHER 1 /* the shaft, horizontal part */
#define ATT_AXIS_TILT 2    /* horizontal, normal to the shaft */

typedef struct att_filter_settings {
    float jerk_density[3];     /* (rad/s³)²/Hz about ATT_AXIS_SWEEP, _FEATHER, _TILT; each > 0 */
    float magnetometer_noise;  /* σ per axis, uT (same unit as the magnetometer observations) */
    float accelerometer_noise; /* σ per axis, m/s² */
    float lever_arm[3];        /* the loom cluster from the pin, loom cluster frame, m (the filter's start) */
    float lever_arm_sigma[3];  /* prior σ of each lever_arm component, m, ≥ 0; 0 = held (not estimated) */
    float sample_period_s;     /* T, nominal (from configuration, never measured) */
} att_filter_settings;

/* Plausibility of the filter's attitude: no oar in a gate points inboard of |sweep| ~80 deg or tilts beyond
 * 40 deg. A filter started mid-stroke can lock on a solution that fits both vectors with invented angular
 * rates (seen on held-out simulated sessions: 120 deg of sweep for 30 s); after this many consecutive
 * implausible samples it starts again from the static estimate. */
#define ATT_FILTER_OUTBOARD_MIN 0.17f      /* cos 80 deg: the shaft's outboard component A[1][1] */
#define ATT_FILTER_TILT_MAX 0.64f          /* sin 40 deg: the shaft's vertical component |A[2][1]| */
#define ATT_FILTER_IMPLAUSIBLE_SAMPLES 10u /* 0.1 s at 100 Hz */
#define ATT_FILTER_LEVER_HOLD_S 2.0f       /* the lever arm is estimated from this long after a (re)start */

typedef struct att_filter {
    float quaternion[4]; /* A, [w x y z] */
    float omega[3];      /* rad/s, rigger frame */
    float alpha[3];      /* rad/s², rigger frame */
    float lever_arm_correction[3]; /* estimated lever arm − settings' lever_arm, loom cluster frame, m */
    float covariance[ATT_FILTER_STATES][ATT_FILTER_STATES];
    uint16_t implausible; /* consecutive samples outside an oar's range (ATT_FILTER_OUTBOARD_MIN, _TILT_MAX) */
    uint32_t samples;     /* updates since the (re)start, saturating (the lever arm's hold) */
    bool valid;
} att_filter;

/* Forget the state (the next update starts from the static estimate). */
void att_filter_reset(att_filter *filter);

/* One sample: predict (if running), then update with the observation. The static settings give the
 * start (att_update) and the reported accelerometer weight, computed on the compensated loom
 * accelerometer. estimate->reset is true at a (re)start. On failure the filter is reset and
 * *estimate untouched; ATT_ERR_ARGUMENT for NULL or settings out of range. */
int att_filter_update(att_filter *filter, const att_filter_settings *settings, const att_settings *static_settings,
                      const att_observation *observation, att_estimate *estimate);

#endif /* ORAC_ATTITUDE_H */
