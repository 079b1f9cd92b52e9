#include "attitude.h"

#include "orac_math.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Below this a vector has no usable direction (all inputs are in uT or m/s², sensor noise ~1e-2). */
#define ATT_MIN_NORM 1e-6f
/* Relative determinant under which the normal matrix counts as singular (directions < ~0.1° apart). */
#define ATT_MIN_DETERMINANT 1e-9f
/* A reference-relative step larger than this (Gibbs norm, tan(θ/2); 0.58 ≈ 60°) means the reference
 * is stale (first sample after a fault, a jump): restart from TRIAD instead of trusting OLAE far
 * from its small-rotation regime. */
#define ATT_MAX_STEP_GIBBS 0.58f

static bool finite3(const float a[3])
{
    return om_vec3_is_finite(om_vec3_load(a));
}

/* a / ‖a‖ into *out; false if a has no direction. */
OM_INLINE bool direction(om_vec3 a, om_vec3 *out)
{
    if (!om_vec3_is_finite(a)) {
        return false;
    }
    float n = om_vec3_norm(a);
    if (!(n > ATT_MIN_NORM)) {
        return false;
    }
    *out = om_vec3_divide(a, n);
    return true;
}

om_vec3 att_calibrate(const att_triad_calibration *calibration, om_vec3 reading)
{
    om_vec3 d = om_vec3_subtract(reading, calibration->offset);
    return om_mat3_multiply_vec3(calibration->matrix, d);
}

float att_accelerometer_weight(float norm_loom, float norm_rigger, float constant_per_g, float base_weight)
{
    if (!isfinite(norm_loom) || !isfinite(norm_rigger) || !isfinite(constant_per_g) || !isfinite(base_weight) ||
        !(base_weight > 0.0f)) {
        return 0.0f;
    }
    if (base_weight > 1.0f) {
        base_weight = 1.0f; /* never more than the magnetometer's weight */
    }
    float scaled = constant_per_g * fabsf(norm_loom - norm_rigger) / ATT_STANDARD_GRAVITY_M_S2;
    if (!(scaled > 1.0f)) {
        return base_weight; /* includes c <= 0 (off) and equal norms: never infinite */
    }
    return base_weight / scaled;
}

void att_two_accelerometer(const float acc1[3], const float acc2[3], float lever_ratio, float out[3])
{
    om_vec3 a1 = om_vec3_load(acc1);
    om_vec3_store(om_vec3_subtract(a1, om_vec3_scale(om_vec3_subtract(a1, om_vec3_load(acc2)), lever_ratio)), out);
}

/* The normal equations of eq. 4.50: H = Σ w (sᵀs I − s sᵀ) (its six distinct elements 00 11 22 01 02 12),
 * g = Σ w 2 (r × R), s = R + r. */
typedef struct olae_sums {
    float h00, h11, h22, h01, h02, h12;
    om_vec3 g;
} olae_sums;

static void olae_add(olae_sums *sums, om_vec3 rigger, om_vec3 loom, float w)
{
    om_vec3 s = om_vec3_add(rigger, loom);
    float ss = om_vec3_dot(s, s);
    sums->h00 += w * (ss - s.array[0] * s.array[0]);
    sums->h11 += w * (ss - s.array[1] * s.array[1]);
    sums->h22 += w * (ss - s.array[2] * s.array[2]);
    sums->h01 -= w * s.array[0] * s.array[1];
    sums->h02 -= w * s.array[0] * s.array[2];
    sums->h12 -= w * s.array[1] * s.array[2];
    sums->g = om_vec3_add(sums->g, om_vec3_scale(om_vec3_cross(loom, rigger), 2.0f * w));
}

/* H b = g, symmetric 3×3 solve by the adjugate. */
static int olae_solve(const olae_sums *sums, om_vec3 *gibbs)
{
    float h00 = sums->h00, h11 = sums->h11, h22 = sums->h22, h01 = sums->h01, h02 = sums->h02, h12 = sums->h12;
    float a00 = h11 * h22 - h12 * h12;
    float a01 = h02 * h12 - h01 * h22;
    float a02 = h01 * h12 - h02 * h11;
    float a11 = h00 * h22 - h02 * h02;
    float a12 = h01 * h02 - h00 * h12;
    float a22 = h00 * h11 - h01 * h01;
    float det = h00 * a00 + h01 * a01 + h02 * a02;
    float trace = h00 + h11 + h22;
    if (!isfinite(det) || !(fabsf(det) > ATT_MIN_DETERMINANT * trace * trace * trace)) {
        return ATT_ERR_COLLINEAR;
    }
    om_mat3 adjugate = {.array = {{a00, a01, a02}, {a01, a11, a12}, {a02, a12, a22}}};
    *gibbs = om_vec3_divide(om_mat3_multiply_vec3(adjugate, sums->g), det);
    return ATT_OK;
}

static const olae_sums OLAE_EMPTY = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, {{0.0f, 0.0f, 0.0f}}};

int att_olae(float rigger[][3], float loom[][3], const float weight[], int n, float gibbs[3])
{
    if ((rigger == NULL) || (loom == NULL) || (weight == NULL) || (gibbs == NULL) || (n < 2)) {
        return ATT_ERR_ARGUMENT;
    }
    olae_sums sums = OLAE_EMPTY;
    for (int i = 0; i < n; i++) {
        olae_add(&sums, om_vec3_load(rigger[i]), om_vec3_load(loom[i]), weight[i]);
    }
    om_vec3 b;
    int result = olae_solve(&sums, &b);
    if (result == ATT_OK) {
        om_vec3_store(b, gibbs);
    }
    return result;
}

void att_cayley(const float gibbs[3], float rotation[3][3])
{
    const float *b = gibbs;
    om_vec3 v = om_vec3_load(gibbs);
    float bb = om_vec3_dot(v, v);
    float d = 1.0f + bb;
    float diag = 1.0f - bb;
    rotation[0][0] = (diag + 2.0f * b[0] * b[0]) / d;
    rotation[0][1] = (2.0f * b[0] * b[1] - 2.0f * b[2]) / d;
    rotation[0][2] = (2.0f * b[0] * b[2] + 2.0f * b[1]) / d;
    rotation[1][0] = (2.0f * b[1] * b[0] + 2.0f * b[2]) / d;
    rotation[1][1] = (diag + 2.0f * b[1] * b[1]) / d;
    rotation[1][2] = (2.0f * b[1] * b[2] - 2.0f * b[0]) / d;
    rotation[2][0] = (2.0f * b[2] * b[0] - 2.0f * b[1]) / d;
    rotation[2][1] = (2.0f * b[2] * b[1] + 2.0f * b[0]) / d;
    rotation[2][2] = (diag + 2.0f * b[2] * b[2]) / d;
}

/* Orthonormal frame [x y z] (columns) from a primary and a secondary direction. */
OM_INLINE int triad_frame(om_vec3 primary, om_vec3 secondary, om_mat3 *frame)
{
    om_vec3 x, c;
    if (!direction(primary, &x) || !direction(secondary, &c)) {
        return ATT_ERR_DEGENERATE;
    }
    om_vec3 y = om_vec3_cross(x, c);
    if (!(om_vec3_norm(y) > 1e-4f)) { /* < ~0.006° apart */
        return ATT_ERR_COLLINEAR;
    }
    (void)direction(y, &y);
    *frame = om_mat3_from_columns(x, y, om_vec3_cross(x, y));
    return ATT_OK;
}

OM_INLINE int triad(om_vec3 rigger1, om_vec3 rigger2, om_vec3 loom1, om_vec3 loom2, om_mat3 *rotation)
{
    om_mat3 fr, fl;
    int result = triad_frame(rigger1, rigger2, &fr);
    if (result == ATT_OK) {
        result = triad_frame(loom1, loom2, &fl);
    }
    if (result != ATT_OK) {
        return result;
    }
    *rotation = om_mat3_multiply_transpose(fr, fl); /* A = F_R F_Lᵀ */
    return ATT_OK;
}

int att_triad(const float rigger1[3], const float rigger2[3], const float loom1[3], const float loom2[3],
              float rotation[3][3])
{
    om_mat3 a;
    int result = triad(om_vec3_load(rigger1), om_vec3_load(rigger2), om_vec3_load(loom1), om_vec3_load(loom2), &a);
    if (result == ATT_OK) {
        om_mat3_store(a, rotation);
    }
    return result;
}

/* q = (1, b)/√(1 + bᵀb) ⊗ q: A ← C(b) A (Hamilton product, A(p ⊗ q) = A(p) A(q)); canonical() also
 * divides by √(1 + bᵀb). */
static om_quat compose_gibbs(om_vec3 b, om_quat q)
{
    return om_quat_canonical(om_quat_multiply(om_quat_from_scalar_vector(1.0f, b), q));
}

void att_angles(float rotation[3][3], bool starboard, float *sweep_rad, float *tilt_rad, float *feather_rad)
{
    om_mat3 a = om_mat3_load(rotation);
    om_vec3 y = om_mat3_column(a, 1); /* the loom axis in the rigger frame */
    om_vec3 z = om_mat3_column(a, 2);
    float horizontal = sqrtf(y.array[0] * y.array[0] + y.array[1] * y.array[1]);
    float alpha = atan2f(-y.array[0], y.array[1]);     /* eq. 4.117-4.119: positive when Y_oar is forward of Y_boat */
    float gamma = atan2f(y.array[2], horizontal);      /* eq. 4.120-4.121 */
    float beta = 0.0f;
    if (horizontal > 1e-6f) {
        om_vec3 yo = om_vec3_make(y.array[0] / horizontal, y.array[1] / horizontal, 0.0f); /* y° */
        om_vec3 zo = om_vec3_make(-y.array[2] * yo.array[0], -y.array[2] * yo.array[1],
                                  om_vec3_dot(y, yo));           /* z° (4.122), z_boat = [0 0 1] */
        om_vec3 xo = om_vec3_make(yo.array[1], -yo.array[0], 0.0f); /* x° = y° × z_boat (4.124) */
        beta = atan2f(om_vec3_dot(z, xo), om_vec3_dot(z, zo));  /* eq. 4.123 with its sign rule */
    }
    float side = starboard ? -1.0f : 1.0f;
    *sweep_rad = side * alpha;
    *tilt_rad = gamma;
    *feather_rad = side * beta;
}

void att_reset(att_estimator *estimator)
{
    if (estimator != NULL) {
        estimator->valid = false;
    }
}

/* Weighted RMS of |R_i − A r_i|. */
static float residual(const om_vec3 rigger[2], const om_vec3 loom[2], const float weight[2], om_mat3 a)
{
    float sum = 0.0f, total = 0.0f;
    for (int i = 0; i < 2; i++) {
        om_vec3 d = om_vec3_subtract(rigger[i], om_mat3_multiply_vec3(a, loom[i]));
        sum += weight[i] * om_vec3_dot(d, d);
        total += weight[i];
    }
    return (total > 0.0f) ? sqrtf(sum / total) : 0.0f;
}

/* The four observed directions (magnetometer, accelerometer in each frame); false if one has none. */
static bool directions(om_vec3 magnetometer_rigger, om_vec3 accelerometer_rigger, om_vec3 magnetometer_loom,
                       om_vec3 accelerometer_loom, om_vec3 rigger[2], om_vec3 loom[2])
{
    return direction(magnetometer_rigger, &rigger[0]) && direction(accelerometer_rigger, &rigger[1]) &&
           direction(magnetometer_loom, &loom[0]) && direction(accelerometer_loom, &loom[1]);
}

static void put_estimate(om_quat q, om_mat3 a, float accelerometer_weight, float residual_rad, bool reset,
                         att_estimate *estimate)
{
    om_quat_store(q, estimate->quaternion);
    om_mat3_store(a, estimate->rotation);
    estimate->accelerometer_weight = accelerometer_weight;
    estimate->residual_rad = residual_rad;
    estimate->reset = reset;
}

int att_update(att_estimator *estimator, const att_settings *settings, const att_observation *observation,
               att_estimate *estimate)
{
    if ((estimator == NULL) || (settings == NULL) || (observation == NULL) || (estimate == NULL)) {
        return ATT_ERR_ARGUMENT;
    }
    om_vec3 accelerometer_loom = observation->accelerometer_loom;
    om_vec3 accelerometer_rigger = observation->accelerometer_rigger;
    om_vec3 rigger[2], loom[2];
    if (!directions(observation->magnetometer_rigger, accelerometer_rigger,
                    observation->magnetometer_loom, accelerometer_loom, rigger, loom)) {
        att_reset(estimator);
        return ATT_ERR_DEGENERATE;
    }
    float weight[2] = {1.0f, att_accelerometer_weight(om_vec3_norm(accelerometer_loom),
                                                      om_vec3_norm(accelerometer_rigger),
                                                      settings->accelerometer_weight_constant,
                                                      settings->accelerometer_base_weight)};
    if (!(weight[1] > 0.0f)) {
        weight[1] = 1e-6f; /* the accelerometer pair is still needed: two vectors fix a rotation */
    }
    om_quat q;
    bool reset = !estimator->valid;
    for (int attempt = 0; attempt < 2; attempt++) {
        if (reset) {
            om_mat3 a;
            int result = triad(rigger[0], rigger[1], loom[0], loom[1], &a);
            if (result != ATT_OK) {
                att_reset(estimator);
                return result;
            }
            q = om_quat_canonical(om_mat3_to_quat(a));
        } else {
            q = om_quat_load(estimator->quaternion);
        }
        bool stale = false;
        for (int iteration = 0; iteration < 2; iteration++) {
            om_mat3 a = om_quat_to_mat3(q);
            olae_sums sums = OLAE_EMPTY; /* r' = A₀ r: solve for the small remaining rotation */
            for (int i = 0; i < 2; i++) {
                olae_add(&sums, rigger[i], om_mat3_multiply_vec3(a, loom[i]), weight[i]);
            }
            om_vec3 b;
            int result = olae_solve(&sums, &b);
            if (result != ATT_OK) {
                att_reset(estimator);
                return result;
            }
            if ((iteration == 0) && !reset && (om_vec3_dot(b, b) > ATT_MAX_STEP_GIBBS * ATT_MAX_STEP_GIBBS)) {
                stale = true;
                break;
            }
            q = compose_gibbs(b, q);
        }
        if (!stale) {
            break;
        }
        reset = true;
    }
    om_quat_store(q, estimator->quaternion);
    estimator->valid = true;
    om_mat3 a = om_quat_to_mat3(q);
    put_estimate(q, a, weight[1], residual(rigger, loom, weight, a), reset, estimate);
    return ATT_OK;
}

/* ---- recursive filter ---------------------------------------------------------------------- */

/* Initial standard deviations at a (re)start: attitude from the static estimate (≈ 2°), rate and
 * acceleration unknown within a stroke's range (3 rad/s, 100 rad/s²). */
#define ATT_FILTER_P0_ATTITUDE (0.03f * 0.03f)
#define ATT_FILTER_P0_RATE 10.0f
#define ATT_FILTER_P0_ACCELERATION 1e4f

void att_filter_reset(att_filter *filter)
{
    if (filter != NULL) {
        filter->valid = false;
    }
}

/* exp(θ) ⊗ q: A ← Rot(θ) A for a rotation vector θ (rigger frame). */
static om_quat rotate_by_vector(om_vec3 theta, om_quat q)
{
    float angle = om_vec3_norm(theta);
    float c = cosf(0.5f * angle);
    float s = (angle > 1e-9f) ? sinf(0.5f * angle) / angle : 0.5f;
    return om_quat_canonical(om_quat_multiply(om_quat_from_scalar_vector(c, om_vec3_scale(theta, s)), q));
}

static bool filter_settings_ok(const att_filter_settings *s)
{
    return finite3(s->jerk_density) && (s->jerk_density[0] > 0.0f) && (s->jerk_density[1] > 0.0f) &&
           (s->jerk_density[2] > 0.0f) && isfinite(s->magnetometer_noise) &&
           (s->magnetometer_noise > 0.0f) && isfinite(s->accelerometer_noise) && (s->accelerometer_noise > 0.0f) &&
           isfinite(s->sample_period_s) && (s->sample_period_s > 0.0f) && finite3(s->lever_arm) &&
           finite3(s->lever_arm_sigma) && (s->lever_arm_sigma[0] >= 0.0f) && (s->lever_arm_sigma[1] >= 0.0f) &&
           (s->lever_arm_sigma[2] >= 0.0f);
}

/* Rotational term at the cluster, rigger frame: α × rr + ω × (ω × rr). */
static om_vec3 rotational_term(om_vec3 omega, om_vec3 alpha, om_vec3 rr)
{
    return om_vec3_add(om_vec3_cross(alpha, rr), om_vec3_cross(omega, om_vec3_cross(omega, rr)));
}

/* The spatial part of the process noise, rigger frame: q_sweep about the pin (z), q_feather about the
 * shaft's horizontal direction s (A ŷ projected), q_tilt about z × s. Shaft vertical (never in rowing):
 * the largest density on every axis. */
static om_mat3 process_axes(om_mat3 a, const float q[3])
{
    om_vec3 s = om_vec3_make(a.array[0][1], a.array[1][1], 0.0f);
    float n = om_vec3_norm(s);
    om_mat3 out;
    if (!(n > 1e-3f)) {
        float big = fmaxf(q[0], fmaxf(q[1], q[2]));
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                out.array[i][j] = (i == j) ? big : 0.0f;
            }
        }
        return out;
    }
    s.array[0] /= n;
    s.array[1] /= n;
    const om_vec3 t = om_vec3_make(-s.array[1], s.array[0], 0.0f); /* z × s */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out.array[i][j] = q[1] * s.array[i] * s.array[j] + q[2] * t.array[i] * t.array[j];
        }
    }
    out.array[2][2] += q[0];
    return out;
}

static void filter_predict(att_filter *f, const att_filter_settings *s)
{
    const float t = s->sample_period_s;
    float (*p)[ATT_FILTER_STATES] = f->covariance;
    /* Φ = [[Φ11, Φ12, T²/2 I, 0], [0, I, T I, 0], [0, 0, I, 0], [0, 0, 0, I]]: Φ11 = I + [θ]× + [θ]×²/2 with θ = ω T + α T²/2, the
     * rotation of this step (an error in the rigger frame turns with it), Φ12 = I T + [ω]× T²/2. */
    om_vec3 omega = om_vec3_load(f->omega), alpha = om_vec3_load(f->alpha);
    om_vec3 theta;
    for (int i = 0; i < 3; i++) {
        theta.array[i] = omega.array[i] * t + 0.5f * alpha.array[i] * t * t;
    }
    om_mat3 th = om_mat3_skew(theta), w = om_mat3_skew(omega);
    om_mat3 th2 = om_mat3_multiply(th, th);
    float phi[ATT_FILTER_STATES][ATT_FILTER_STATES];
    memset(phi, 0, sizeof phi);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            float eye = (i == j) ? 1.0f : 0.0f;
            phi[i][j] = eye + th.array[i][j] + th2.array[i][j] * 0.5f;
            phi[i][3 + j] = eye * t + w.array[i][j] * t * t * 0.5f;
        }
        phi[i][6 + i] = 0.5f * t * t;
        phi[3 + i][3 + i] = 1.0f;
        phi[3 + i][6 + i] = t;
        phi[6 + i][6 + i] = 1.0f;
        phi[9 + i][9 + i] = 1.0f; /* the lever arm: constant */
    }
    om_mat3 axes = process_axes(om_quat_to_mat3(om_quat_load(f->quaternion)), s->jerk_density);
    /* the mean: A ← Rot(ω T + α T²/2) A, ω ← ω + α T */
    om_vec3_store(om_vec3_add(omega, om_vec3_scale(alpha, t)), f->omega);
    om_quat_store(rotate_by_vector(theta, om_quat_load(f->quaternion)), f->quaternion);
    /* P ← Φ P Φᵀ + Q, Q = [T⁵/20 T⁴/8 T³/6; T⁴/8 T³/3 T²/2; T³/6 T²/2 T] ⊗ axes (none on the lever arm) */
    float tmp[ATT_FILTER_STATES][ATT_FILTER_STATES];
    for (int i = 0; i < ATT_FILTER_STATES; i++) {
        for (int j = 0; j < ATT_FILTER_STATES; j++) {
            float sum = 0.0f;
            for (int k = 0; k < ATT_FILTER_STATES; k++) {
                sum += phi[i][k] * p[k][j];
            }
            tmp[i][j] = sum;
        }
    }
    const float qb[3][3] = {{t * t * t * t * t / 20.0f, t * t * t * t / 8.0f, t * t * t / 6.0f},
                            {t * t * t * t / 8.0f, t * t * t / 3.0f, t * t / 2.0f},
                            {t * t * t / 6.0f, t * t / 2.0f, t}};
    for (int i = 0; i < ATT_FILTER_STATES; i++) {
        for (int j = i; j < ATT_FILTER_STATES; j++) {
            float sum = ((i < 9) && (j < 9)) ? qb[i / 3][j / 3] * axes.array[i % 3][j % 3] : 0.0f;
            for (int k = 0; k < ATT_FILTER_STATES; k++) {
                sum += tmp[i][k] * phi[j][k];
            }
            p[i][j] = sum;
            p[j][i] = sum;
        }
    }
}

/* sign [v]× into rows row..row+2 of h at column offset c. */
static void put_skew(float h[6][ATT_FILTER_STATES], int row, int c, om_vec3 v, float sign)
{
    om_mat3 k = om_mat3_skew(om_vec3_scale(v, sign));
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (i != j) {
                h[row + i][c + j] = k.array[i][j];
            }
        }
    }
}

/* The loom cluster's lever arm from the pin (configured + estimated correction), loom frame. */
static om_vec3 lever_arm(const att_filter *f, const att_filter_settings *s)
{
    return om_vec3_add(om_vec3_load(s->lever_arm), om_vec3_load(f->lever_arm_correction));
}

static void filter_correct(att_filter *f, const att_filter_settings *s, const att_observation *obs)
{
    float (*p)[ATT_FILTER_STATES] = f->covariance;
    om_mat3 a = om_quat_to_mat3(om_quat_load(f->quaternion));
    om_vec3 wv = om_vec3_load(f->omega), al = om_vec3_load(f->alpha);
    om_vec3 rr = om_mat3_multiply_vec3(a, lever_arm(f, s));
    om_vec3 arot = rotational_term(wv, al, rr);
    om_vec3 amu = om_mat3_multiply_vec3(a, obs->magnetometer_loom);
    om_vec3 afu = om_mat3_multiply_vec3(a, obs->accelerometer_loom);
    om_vec3 nu_mag = om_vec3_subtract(obs->magnetometer_rigger, amu);
    om_vec3 nu_acc = om_vec3_subtract(obs->accelerometer_rigger, om_vec3_subtract(afu, arot));
    float nu[6] = {nu_mag.array[0], nu_mag.array[1], nu_mag.array[2],
                   nu_acc.array[0], nu_acc.array[1], nu_acc.array[2]};
    float h[6][ATT_FILTER_STATES];
    memset(h, 0, sizeof h);
    put_skew(h, 0, 0, amu, -1.0f); /* ∂(A m_u)/∂δθ = −[A m_u]× */
    /* ∂h_f/∂δθ = −[A f_u]× + ([α]× + [ω]×[ω]×)[rr]× */
    om_mat3 sk_r = om_mat3_skew(rr), sk_a = om_mat3_skew(al), sk_w = om_mat3_skew(wv);
    float wr = om_vec3_dot(wv, rr);
    om_mat3 mm; /* [α]× + [ω]×² (summed left to right: sk_a first) */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            mm.array[i][j] = sk_a.array[i][j] + sk_w.array[i][0] * sk_w.array[0][j] +
                             sk_w.array[i][1] * sk_w.array[1][j] + sk_w.array[i][2] * sk_w.array[2][j];
        }
    }
    om_mat3 mr = om_mat3_multiply(mm, sk_r), ma = om_mat3_multiply(mm, a);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            h[3 + i][j] = mr.array[i][j];
            /* ∂h_f/∂δω = −(ω rrᵀ + (ω·rr) I − 2 rr ωᵀ) */
            h[3 + i][3 + j] = -(wv.array[i] * rr.array[j] + ((i == j) ? wr : 0.0f) - 2.0f * rr.array[i] * wv.array[j]);
            h[3 + i][6 + j] = sk_r.array[i][j]; /* ∂h_f/∂δα = [rr]× */
            h[3 + i][9 + j] = -ma.array[i][j];  /* ∂h_f/∂δr = −([α]× + [ω]×²) A */
        }
    }
    float afu_skew[6][ATT_FILTER_STATES];
    memset(afu_skew, 0, sizeof afu_skew);
    put_skew(afu_skew, 3, 0, afu, -1.0f);
    for (int i = 3; i < 6; i++) {
        for (int j = 0; j < 3; j++) {
            h[i][j] += afu_skew[i][j];
        }
    }
    const float r_mag = s->magnetometer_noise * s->magnetometer_noise;
    const float r_acc = s->accelerometer_noise * s->accelerometer_noise;
    float dx[ATT_FILTER_STATES] = {0};
    for (int m = 0; m < 6; m++) {
        float ph[ATT_FILTER_STATES];
        float hs = 0.0f, hdx = 0.0f;
        for (int i = 0; i < ATT_FILTER_STATES; i++) {
            float sum = 0.0f;
            for (int k = 0; k < ATT_FILTER_STATES; k++) {
                sum += p[i][k] * h[m][k];
            }
            ph[i] = sum;
        }
        for (int i = 0; i < ATT_FILTER_STATES; i++) {
            hs += h[m][i] * ph[i];
            hdx += h[m][i] * dx[i];
        }
        float sv = hs + ((m < 3) ? r_mag : r_acc);
        float innovation = nu[m] - hdx;
        for (int i = 0; i < ATT_FILTER_STATES; i++) {
            dx[i] += ph[i] / sv * innovation;
        }
        for (int i = 0; i < ATT_FILTER_STATES; i++) {
            for (int j = i; j < ATT_FILTER_STATES; j++) {
                float v = p[i][j] - ph[i] * ph[j] / sv;
                p[i][j] = v;
                p[j][i] = v;
            }
        }
    }
    om_vec3 half = om_vec3_make(0.5f * dx[0], 0.5f * dx[1], 0.5f * dx[2]);
    om_quat_store(compose_gibbs(half, om_quat_load(f->quaternion)), f->quaternion);
    for (int i = 0; i < 3; i++) {
        f->omega[i] += dx[3 + i];
        f->alpha[i] += dx[6 + i];
        f->lever_arm_correction[i] += dx[9 + i];
    }
}

static bool filter_finite(const att_filter *f)
{
    for (int i = 0; i < ATT_FILTER_STATES; i++) {
        if (!isfinite(f->covariance[i][i]) || !(f->covariance[i][i] >= 0.0f)) {
            return false;
        }
    }
    return isfinite(f->quaternion[0]) && finite3(&f->quaternion[1]) && finite3(f->omega) && finite3(f->alpha) &&
           finite3(f->lever_arm_correction);
}

int att_filter_update(att_filter *filter, const att_filter_settings *settings, const att_settings *static_settings,
                      const att_observation *observation, att_estimate *estimate)
{
    if ((filter == NULL) || (settings == NULL) || (static_settings == NULL) || (observation == NULL) ||
        (estimate == NULL) || !filter_settings_ok(settings)) {
        return ATT_ERR_ARGUMENT;
    }
    if (!om_vec3_is_finite(observation->magnetometer_loom) || !om_vec3_is_finite(observation->accelerometer_loom) ||
        !om_vec3_is_finite(observation->magnetometer_rigger) || !om_vec3_is_finite(observation->accelerometer_rigger)) {
        att_filter_reset(filter);
        return ATT_ERR_DEGENERATE;
    }
    bool reset = !filter->valid;
    if (reset) {
        att_estimator start;
        att_estimate first;
        att_reset(&start);
        int result = att_update(&start, static_settings, observation, &first);
        if (result != ATT_OK) {
            att_filter_reset(filter);
            return result;
        }
        memcpy(filter->quaternion, first.quaternion, sizeof filter->quaternion);
        memset(filter->omega, 0, sizeof filter->omega);
        memset(filter->alpha, 0, sizeof filter->alpha);
        memset(filter->lever_arm_correction, 0, sizeof filter->lever_arm_correction);
        memset(filter->covariance, 0, sizeof filter->covariance);
        for (int i = 0; i < 3; i++) {
            filter->covariance[i][i] = ATT_FILTER_P0_ATTITUDE;
            filter->covariance[3 + i][3 + i] = ATT_FILTER_P0_RATE;
            filter->covariance[6 + i][6 + i] = ATT_FILTER_P0_ACCELERATION;
        }
        filter->implausible = 0u;
        filter->samples = 0u;
        filter->valid = true;
    } else {
        filter_predict(filter, settings);
    }
    /* the lever arm is held (covariance 0) through the start transient, then estimated from its prior */
    if (filter->samples == (uint32_t)lroundf(ATT_FILTER_LEVER_HOLD_S / settings->sample_period_s)) {
        for (int i = 0; i < ATT_FILTER_STATES; i++) {
            for (int j = 9; j < ATT_FILTER_STATES; j++) {
                filter->covariance[i][j] = 0.0f;
                filter->covariance[j][i] = 0.0f;
            }
        }
        for (int i = 0; i < 3; i++) {
            filter->covariance[9 + i][9 + i] = settings->lever_arm_sigma[i] * settings->lever_arm_sigma[i];
        }
    }
    if (filter->samples < UINT32_MAX) {
        filter->samples++;
    }
    filter_correct(filter, settings, observation);
    if (!filter_finite(filter)) {
        att_filter_reset(filter);
        return ATT_ERR_DEGENERATE;
    }
    /* Quality: the static residual and eq. 4.92 weight on the compensated loom accelerometer. */
    om_quat q = om_quat_load(filter->quaternion);
    om_mat3 a = om_quat_to_mat3(q);
    if ((a.array[1][1] < ATT_FILTER_OUTBOARD_MIN) || (fabsf(a.array[2][1]) > ATT_FILTER_TILT_MAX)) {
        filter->implausible++;
        if (filter->implausible >= ATT_FILTER_IMPLAUSIBLE_SAMPLES) {
            filter->valid = false; /* the next sample starts again from the static estimate */
        }
    } else {
        filter->implausible = 0u;
    }
    om_vec3 rr = om_mat3_multiply_vec3(a, lever_arm(filter, settings));
    om_vec3 arot = rotational_term(om_vec3_load(filter->omega), om_vec3_load(filter->alpha), rr);
    om_vec3 accelerometer_rigger = observation->accelerometer_rigger;
    om_vec3 compensated = om_vec3_subtract(observation->accelerometer_loom,
                                           om_mat3_transpose_multiply_vec3(a, arot)); /* − Aᵀ arot */
    om_vec3 rigger[2], loom[2];
    if (!directions(observation->magnetometer_rigger, accelerometer_rigger,
                    observation->magnetometer_loom, compensated, rigger, loom)) {
        att_filter_reset(filter);
        return ATT_ERR_DEGENERATE;
    }
    float weight[2] = {1.0f, att_accelerometer_weight(om_vec3_norm(compensated), om_vec3_norm(accelerometer_rigger),
                                                      static_settings->accelerometer_weight_constant,
                                                      static_settings->accelerometer_base_weight)};
    put_estimate(q, a, weight[1], residual(rigger, loom, weight, a), reset, estimate);
    return ATT_OK;
}
