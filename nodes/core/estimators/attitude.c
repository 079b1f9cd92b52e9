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
