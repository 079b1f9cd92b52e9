#include "attitude.h"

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

static float dot3(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const float a[3], const float b[3], float out[3])
{
    float x = a[1] * b[2] - a[2] * b[1];
    float y = a[2] * b[0] - a[0] * b[2];
    float z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static float norm3(const float a[3])
{
    return sqrtf(dot3(a, a));
}

static bool finite3(const float a[3])
{
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* a / ‖a‖ into out; false if a has no direction. */
static bool normalise3(const float a[3], float out[3])
{
    if (!finite3(a)) {
        return false;
    }
    float n = norm3(a);
    if (!(n > ATT_MIN_NORM)) {
        return false;
    }
    out[0] = a[0] / n;
    out[1] = a[1] / n;
    out[2] = a[2] / n;
    return true;
}

static void rotate3(float m[3][3], const float v[3], float out[3])
{
    float x = m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2];
    float y = m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2];
    float z = m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

void att_calibrate(const att_triad_calibration *calibration, const float reading[3], float calibrated[3])
{
    float d[3] = {reading[0] - calibration->offset[0], reading[1] - calibration->offset[1],
                  reading[2] - calibration->offset[2]};
    const float(*m)[3] = calibration->matrix;
    for (int i = 0; i < 3; i++) {
        calibrated[i] = m[i][0] * d[0] + m[i][1] * d[1] + m[i][2] * d[2];
    }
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
    for (int i = 0; i < 3; i++) {
        out[i] = acc1[i] - (acc1[i] - acc2[i]) * lever_ratio;
    }
}

int att_olae(float rigger[][3], float loom[][3], const float weight[], int n, float gibbs[3])
{
    if ((rigger == NULL) || (loom == NULL) || (weight == NULL) || (gibbs == NULL) || (n < 2)) {
        return ATT_ERR_ARGUMENT;
    }
    /* H = Σ w (sᵀs I − s sᵀ), g = Σ w 2 (r × R), s = R + r (the normal equations of eq. 4.50). */
    float h00 = 0.0f, h01 = 0.0f, h02 = 0.0f, h11 = 0.0f, h12 = 0.0f, h22 = 0.0f;
    float g[3] = {0.0f, 0.0f, 0.0f};
    for (int i = 0; i < n; i++) {
        float s[3] = {rigger[i][0] + loom[i][0], rigger[i][1] + loom[i][1], rigger[i][2] + loom[i][2]};
        float w = weight[i];
        float ss = dot3(s, s);
        h00 += w * (ss - s[0] * s[0]);
        h11 += w * (ss - s[1] * s[1]);
        h22 += w * (ss - s[2] * s[2]);
        h01 -= w * s[0] * s[1];
        h02 -= w * s[0] * s[2];
        h12 -= w * s[1] * s[2];
        float c[3];
        cross3(loom[i], rigger[i], c);
        g[0] += 2.0f * w * c[0];
        g[1] += 2.0f * w * c[1];
        g[2] += 2.0f * w * c[2];
    }
    /* Symmetric 3×3 solve by the adjugate. */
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
    gibbs[0] = (a00 * g[0] + a01 * g[1] + a02 * g[2]) / det;
    gibbs[1] = (a01 * g[0] + a11 * g[1] + a12 * g[2]) / det;
    gibbs[2] = (a02 * g[0] + a12 * g[1] + a22 * g[2]) / det;
    return ATT_OK;
}

void att_cayley(const float gibbs[3], float rotation[3][3])
{
    const float *b = gibbs;
    float bb = dot3(b, b);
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
static int triad_frame(const float primary[3], const float secondary[3], float frame[3][3])
{
    float x[3], y[3], z[3], c[3];
    if (!normalise3(primary, x) || !normalise3(secondary, c)) {
        return ATT_ERR_DEGENERATE;
    }
    cross3(x, c, y);
    if (!(norm3(y) > 1e-4f)) { /* < ~0.006° apart */
        return ATT_ERR_COLLINEAR;
    }
    (void)normalise3(y, y);
    cross3(x, y, z);
    for (int i = 0; i < 3; i++) {
        frame[i][0] = x[i];
        frame[i][1] = y[i];
        frame[i][2] = z[i];
    }
    return ATT_OK;
}

int att_triad(const float rigger1[3], const float rigger2[3], const float loom1[3], const float loom2[3],
              float rotation[3][3])
{
    float fr[3][3], fl[3][3];
    int result = triad_frame(rigger1, rigger2, fr);
    if (result == ATT_OK) {
        result = triad_frame(loom1, loom2, fl);
    }
    if (result != ATT_OK) {
        return result;
    }
    for (int i = 0; i < 3; i++) { /* A = F_R F_Lᵀ */
        for (int j = 0; j < 3; j++) {
            rotation[i][j] = fr[i][0] * fl[j][0] + fr[i][1] * fl[j][1] + fr[i][2] * fl[j][2];
        }
    }
    return ATT_OK;
}

/* A(q) for a unit quaternion [w x y z]: A = (w² − vᵀv) I + 2 v vᵀ + 2 w [v]×. */
static void quaternion_to_rotation(const float q[4], float m[3][3])
{
    float w = q[0], x = q[1], y = q[2], z = q[3];
    m[0][0] = w * w + x * x - y * y - z * z;
    m[0][1] = 2.0f * (x * y - w * z);
    m[0][2] = 2.0f * (x * z + w * y);
    m[1][0] = 2.0f * (x * y + w * z);
    m[1][1] = w * w - x * x + y * y - z * z;
    m[1][2] = 2.0f * (y * z - w * x);
    m[2][0] = 2.0f * (x * z - w * y);
    m[2][1] = 2.0f * (y * z + w * x);
    m[2][2] = w * w - x * x - y * y + z * z;
}

/* Shepperd's method: the largest of w², x², y², z² picks the well-conditioned formula. */
static void rotation_to_quaternion(float m[3][3], float q[4])
{
    float trace = m[0][0] + m[1][1] + m[2][2];
    if ((trace >= m[0][0]) && (trace >= m[1][1]) && (trace >= m[2][2])) {
        float s = 2.0f * sqrtf(fmaxf(1.0f + trace, 0.0f));
        q[0] = 0.25f * s;
        q[1] = (m[2][1] - m[1][2]) / s;
        q[2] = (m[0][2] - m[2][0]) / s;
        q[3] = (m[1][0] - m[0][1]) / s;
    } else if ((m[0][0] >= m[1][1]) && (m[0][0] >= m[2][2])) {
        float s = 2.0f * sqrtf(fmaxf(1.0f + m[0][0] - m[1][1] - m[2][2], 0.0f));
        q[0] = (m[2][1] - m[1][2]) / s;
        q[1] = 0.25f * s;
        q[2] = (m[0][1] + m[1][0]) / s;
        q[3] = (m[0][2] + m[2][0]) / s;
    } else if (m[1][1] >= m[2][2]) {
        float s = 2.0f * sqrtf(fmaxf(1.0f - m[0][0] + m[1][1] - m[2][2], 0.0f));
        q[0] = (m[0][2] - m[2][0]) / s;
        q[1] = (m[0][1] + m[1][0]) / s;
        q[2] = 0.25f * s;
        q[3] = (m[1][2] + m[2][1]) / s;
    } else {
        float s = 2.0f * sqrtf(fmaxf(1.0f - m[0][0] - m[1][1] + m[2][2], 0.0f));
        q[0] = (m[1][0] - m[0][1]) / s;
        q[1] = (m[0][2] + m[2][0]) / s;
        q[2] = (m[1][2] + m[2][1]) / s;
        q[3] = 0.25f * s;
    }
}

/* Unit length, w ≥ 0 (q and −q are the same rotation). */
static void quaternion_normalise(float q[4])
{
    float n = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    float s = (q[0] < 0.0f) ? -1.0f / n : 1.0f / n;
    for (int i = 0; i < 4; i++) {
        q[i] *= s;
    }
}

/* q = (1, b)/√(1 + bᵀb) ⊗ q: A ← C(b) A (Hamilton product, A(p ⊗ q) = A(p) A(q)). */
static void quaternion_compose_gibbs(const float b[3], float q[4])
{
    float w = q[0], x = q[1], y = q[2], z = q[3];
    float r[4] = {
        w - b[0] * x - b[1] * y - b[2] * z,
        x + b[0] * w + b[1] * z - b[2] * y,
        y - b[0] * z + b[1] * w + b[2] * x,
        z + b[0] * y - b[1] * x + b[2] * w,
    };
    memcpy(q, r, sizeof r);
    quaternion_normalise(q); /* also divides by √(1 + bᵀb) */
}

void att_angles(float rotation[3][3], bool starboard, float *sweep_rad, float *tilt_rad, float *feather_rad)
{
    float y[3] = {rotation[0][1], rotation[1][1], rotation[2][1]}; /* the loom axis in the rigger frame */
    float z[3] = {rotation[0][2], rotation[1][2], rotation[2][2]};
    float horizontal = sqrtf(y[0] * y[0] + y[1] * y[1]);
    float alpha = atan2f(-y[0], y[1]);        /* eq. 4.117-4.119: positive when Y_oar is forward of Y_boat */
    float gamma = atan2f(y[2], horizontal);   /* eq. 4.120-4.121 */
    float beta = 0.0f;
    if (horizontal > 1e-6f) {
        float yo[3] = {y[0] / horizontal, y[1] / horizontal, 0.0f}; /* y° */
        float zo[3] = {-y[2] * yo[0], -y[2] * yo[1], dot3(y, yo)}; /* z° (4.122), z_boat = [0 0 1] */
        float xo[3] = {yo[1], -yo[0], 0.0f};                        /* x° = y° × z_boat (4.124) */
        beta = atan2f(dot3(z, xo), dot3(z, zo));                    /* eq. 4.123 with its sign rule */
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
static float residual(float rigger[2][3], float loom[2][3], const float weight[2], float a[3][3])
{
    float sum = 0.0f, total = 0.0f;
    for (int i = 0; i < 2; i++) {
        float p[3];
        rotate3(a, loom[i], p);
        float d[3] = {rigger[i][0] - p[0], rigger[i][1] - p[1], rigger[i][2] - p[2]};
        sum += weight[i] * dot3(d, d);
        total += weight[i];
    }
    return (total > 0.0f) ? sqrtf(sum / total) : 0.0f;
}

int att_update(att_estimator *estimator, const att_settings *settings, const att_observation *observation,
               att_estimate *estimate)
{
    if ((estimator == NULL) || (settings == NULL) || (observation == NULL) || (estimate == NULL)) {
        return ATT_ERR_ARGUMENT;
    }
    float rigger[2][3], loom[2][3];
    if (!normalise3(observation->magnetometer_rigger, rigger[0]) ||
        !normalise3(observation->accelerometer_rigger, rigger[1]) ||
        !normalise3(observation->magnetometer_loom, loom[0]) ||
        !normalise3(observation->accelerometer_loom, loom[1])) {
        att_reset(estimator);
        return ATT_ERR_DEGENERATE;
    }
    float weight[2] = {
        1.0f, att_accelerometer_weight(norm3(observation->accelerometer_loom),
                                       norm3(observation->accelerometer_rigger),
                                       settings->accelerometer_weight_constant, settings->accelerometer_base_weight)};
    if (!(weight[1] > 0.0f)) {
        weight[1] = 1e-6f; /* the accelerometer pair is still needed: two vectors fix a rotation */
    }
    float q[4];
    bool reset = !estimator->valid;
    for (int attempt = 0; attempt < 2; attempt++) {
        if (reset) {
            float a[3][3];
            int result = att_triad(rigger[0], rigger[1], loom[0], loom[1], a);
            if (result != ATT_OK) {
                att_reset(estimator);
                return result;
            }
            rotation_to_quaternion(a, q);
            quaternion_normalise(q);
        } else {
            memcpy(q, estimator->quaternion, sizeof q);
        }
        bool stale = false;
        for (int iteration = 0; iteration < 2; iteration++) {
            float a[3][3], moved[2][3], b[3];
            quaternion_to_rotation(q, a);
            rotate3(a, loom[0], moved[0]); /* r' = A₀ r: solve for the small remaining rotation */
            rotate3(a, loom[1], moved[1]);
            int result = att_olae(rigger, moved, weight, 2, b);
            if (result != ATT_OK) {
                att_reset(estimator);
                return result;
            }
            if ((iteration == 0) && !reset && (dot3(b, b) > ATT_MAX_STEP_GIBBS * ATT_MAX_STEP_GIBBS)) {
                stale = true;
                break;
            }
            quaternion_compose_gibbs(b, q);
        }
        if (!stale) {
            break;
        }
        reset = true;
    }
    memcpy(estimator->quaternion, q, sizeof q);
    estimator->valid = true;
    memcpy(estimate->quaternion, q, sizeof q);
    quaternion_to_rotation(q, estimate->rotation);
    estimate->accelerometer_weight = weight[1];
    estimate->residual_rad = residual(rigger, loom, weight, estimate->rotation);
    estimate->reset = reset;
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

/* q ← exp(θ) ⊗ q: A ← Rot(θ) A for a rotation vector θ (rigger frame). */
static void quaternion_rotate_vector(const float theta[3], float q[4])
{
    float angle = norm3(theta);
    float c = cosf(0.5f * angle);
    float s = (angle > 1e-9f) ? sinf(0.5f * angle) / angle : 0.5f;
    float p[4] = {c, s * theta[0], s * theta[1], s * theta[2]};
    float w = q[0], x = q[1], y = q[2], z = q[3];
    float r[4] = {
        p[0] * w - p[1] * x - p[2] * y - p[3] * z,
        p[0] * x + p[1] * w + p[2] * z - p[3] * y,
        p[0] * y - p[1] * z + p[2] * w + p[3] * x,
        p[0] * z + p[1] * y - p[2] * x + p[3] * w,
    };
    memcpy(q, r, sizeof r);
    quaternion_normalise(q);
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
static void rotational_term(const float omega[3], const float alpha[3], const float rr[3], float out[3])
{
    float a[3], wr[3], wwr[3];
    cross3(alpha, rr, a);
    cross3(omega, rr, wr);
    cross3(omega, wr, wwr);
    for (int i = 0; i < 3; i++) {
        out[i] = a[i] + wwr[i];
    }
}

/* The spatial part of the process noise, rigger frame: q_sweep about the pin (z), q_feather about the
 * shaft's horizontal direction s (A ŷ projected), q_tilt about z × s. Shaft vertical (never in rowing):
 * the largest density on every axis. */
static void process_axes(float a[3][3], const float q[3], float out[3][3])
{
    float s[3] = {a[0][1], a[1][1], 0.0f};
    float n = norm3(s);
    if (!(n > 1e-3f)) {
        float big = fmaxf(q[0], fmaxf(q[1], q[2]));
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                out[i][j] = (i == j) ? big : 0.0f;
            }
        }
        return;
    }
    s[0] /= n;
    s[1] /= n;
    const float t[3] = {-s[1], s[0], 0.0f}; /* z × s */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out[i][j] = q[1] * s[i] * s[j] + q[2] * t[i] * t[j];
        }
    }
    out[2][2] += q[0];
}

static void filter_predict(att_filter *f, const att_filter_settings *s)
{
    const float t = s->sample_period_s;
    float (*p)[ATT_FILTER_STATES] = f->covariance;
    /* Φ = [[Φ11, Φ12, T²/2 I, 0], [0, I, T I, 0], [0, 0, I, 0], [0, 0, 0, I]]: Φ11 = I + [θ]× + [θ]×²/2 with θ = ω T + α T²/2, the
     * rotation of this step (an error in the rigger frame turns with it), Φ12 = I T + [ω]× T²/2. */
    float theta[3];
    for (int i = 0; i < 3; i++) {
        theta[i] = f->omega[i] * t + 0.5f * f->alpha[i] * t * t;
    }
    float th[3][3] = {{0.0f, -theta[2], theta[1]}, {theta[2], 0.0f, -theta[0]}, {-theta[1], theta[0], 0.0f}};
    float w[3][3] = {{0.0f, -f->omega[2], f->omega[1]}, {f->omega[2], 0.0f, -f->omega[0]},
                     {-f->omega[1], f->omega[0], 0.0f}};
    float phi[ATT_FILTER_STATES][ATT_FILTER_STATES];
    memset(phi, 0, sizeof phi);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            float th2 = th[i][0] * th[0][j] + th[i][1] * th[1][j] + th[i][2] * th[2][j];
            float eye = (i == j) ? 1.0f : 0.0f;
            phi[i][j] = eye + th[i][j] + th2 * 0.5f;
            phi[i][3 + j] = eye * t + w[i][j] * t * t * 0.5f;
        }
        phi[i][6 + i] = 0.5f * t * t;
        phi[3 + i][3 + i] = 1.0f;
        phi[3 + i][6 + i] = t;
        phi[6 + i][6 + i] = 1.0f;
        phi[9 + i][9 + i] = 1.0f; /* the lever arm: constant */
    }
    float a[3][3], axes[3][3];
    quaternion_to_rotation(f->quaternion, a);
    process_axes(a, s->jerk_density, axes);
    /* the mean: A ← Rot(ω T + α T²/2) A, ω ← ω + α T */
    for (int i = 0; i < 3; i++) {
        f->omega[i] += f->alpha[i] * t;
    }
    quaternion_rotate_vector(theta, f->quaternion);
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
            float sum = ((i < 9) && (j < 9)) ? qb[i / 3][j / 3] * axes[i % 3][j % 3] : 0.0f;
            for (int k = 0; k < ATT_FILTER_STATES; k++) {
                sum += tmp[i][k] * phi[j][k];
            }
            p[i][j] = sum;
            p[j][i] = sum;
        }
    }
}

/* [v]× into rows 0..2 of h at column offset c, scaled by sign. */
static void put_skew(float h[6][ATT_FILTER_STATES], int row, int c, const float v[3], float sign)
{
    h[row + 0][c + 1] = -sign * v[2];
    h[row + 0][c + 2] = sign * v[1];
    h[row + 1][c + 0] = sign * v[2];
    h[row + 1][c + 2] = -sign * v[0];
    h[row + 2][c + 0] = -sign * v[1];
    h[row + 2][c + 1] = sign * v[0];
}

static void filter_correct(att_filter *f, const att_filter_settings *s, const att_observation *obs)
{
    float (*p)[ATT_FILTER_STATES] = f->covariance;
    float a[3][3], rr[3], arot[3], amu[3], afu[3];
    quaternion_to_rotation(f->quaternion, a);
    const float lever[3] = {s->lever_arm[0] + f->lever_arm_correction[0], s->lever_arm[1] + f->lever_arm_correction[1],
                            s->lever_arm[2] + f->lever_arm_correction[2]};
    rotate3(a, lever, rr);
    rotational_term(f->omega, f->alpha, rr, arot);
    rotate3(a, obs->magnetometer_loom, amu);
    rotate3(a, obs->accelerometer_loom, afu);
    float nu[6];
    for (int i = 0; i < 3; i++) {
        nu[i] = obs->magnetometer_rigger[i] - amu[i];
        nu[3 + i] = obs->accelerometer_rigger[i] - (afu[i] - arot[i]);
    }
    float h[6][ATT_FILTER_STATES];
    memset(h, 0, sizeof h);
    put_skew(h, 0, 0, amu, -1.0f); /* ∂(A m_u)/∂δθ = −[A m_u]× */
    /* ∂h_f/∂δθ = −[A f_u]× + ([α]× + [ω]×[ω]×)[rr]× */
    const float *wv = f->omega, *al = f->alpha;
    float sk_r[3][3] = {{0.0f, -rr[2], rr[1]}, {rr[2], 0.0f, -rr[0]}, {-rr[1], rr[0], 0.0f}};
    float sk_a[3][3] = {{0.0f, -al[2], al[1]}, {al[2], 0.0f, -al[0]}, {-al[1], al[0], 0.0f}};
    float sk_w[3][3] = {{0.0f, -wv[2], wv[1]}, {wv[2], 0.0f, -wv[0]}, {-wv[1], wv[0], 0.0f}};
    float wr = dot3(wv, rr);
    float mm[3][3]; /* [α]× + [ω]×² */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            mm[i][j] = sk_a[i][j] + sk_w[i][0] * sk_w[0][j] + sk_w[i][1] * sk_w[1][j] + sk_w[i][2] * sk_w[2][j];
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            float mr = mm[i][0] * sk_r[0][j] + mm[i][1] * sk_r[1][j] + mm[i][2] * sk_r[2][j];
            h[3 + i][j] = mr;
            /* ∂h_f/∂δω = −(ω rrᵀ + (ω·rr) I − 2 rr ωᵀ) */
            h[3 + i][3 + j] = -(wv[i] * rr[j] + ((i == j) ? wr : 0.0f) - 2.0f * rr[i] * wv[j]);
            h[3 + i][6 + j] = sk_r[i][j]; /* ∂h_f/∂δα = [rr]× */
            /* ∂h_f/∂δr = −([α]× + [ω]×²) A */
            h[3 + i][9 + j] = -(mm[i][0] * a[0][j] + mm[i][1] * a[1][j] + mm[i][2] * a[2][j]);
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
    float half[3] = {0.5f * dx[0], 0.5f * dx[1], 0.5f * dx[2]};
    quaternion_compose_gibbs(half, f->quaternion);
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
    if (!finite3(observation->magnetometer_loom) || !finite3(observation->accelerometer_loom) ||
        !finite3(observation->magnetometer_rigger) || !finite3(observation->accelerometer_rigger)) {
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
    float a[3][3], rr[3], arot[3], arot_loom[3], compensated[3];
    quaternion_to_rotation(filter->quaternion, a);
    if ((a[1][1] < ATT_FILTER_OUTBOARD_MIN) || (fabsf(a[2][1]) > ATT_FILTER_TILT_MAX)) {
        filter->implausible++;
        if (filter->implausible >= ATT_FILTER_IMPLAUSIBLE_SAMPLES) {
            filter->valid = false; /* the next sample starts again from the static estimate */
        }
    } else {
        filter->implausible = 0u;
    }
    float lever[3];
    for (int i = 0; i < 3; i++) {
        lever[i] = settings->lever_arm[i] + filter->lever_arm_correction[i];
    }
    rotate3(a, lever, rr);
    rotational_term(filter->omega, filter->alpha, rr, arot);
    for (int i = 0; i < 3; i++) { /* Aᵀ arot */
        arot_loom[i] = a[0][i] * arot[0] + a[1][i] * arot[1] + a[2][i] * arot[2];
        compensated[i] = observation->accelerometer_loom[i] - arot_loom[i];
    }
    float rigger[2][3], loom[2][3];
    if (!normalise3(observation->magnetometer_rigger, rigger[0]) ||
        !normalise3(observation->accelerometer_rigger, rigger[1]) ||
        !normalise3(observation->magnetometer_loom, loom[0]) || !normalise3(compensated, loom[1])) {
        att_filter_reset(filter);
        return ATT_ERR_DEGENERATE;
    }
    float weight[2] = {1.0f, att_accelerometer_weight(norm3(compensated), norm3(observation->accelerometer_rigger),
                                                      static_settings->accelerometer_weight_constant,
                                                      static_settings->accelerometer_base_weight)};
    memcpy(estimate->quaternion, filter->quaternion, sizeof filter->quaternion);
    memcpy(estimate->rotation, a, sizeof a);
    estimate->accelerometer_weight = weight[1];
    estimate->residual_rad = residual(rigger, loom, weight, a);
    estimate->reset = reset;
    return ATT_OK;
}
