/*
 * ORAC value-type maths for the estimators: 3-vectors, unit quaternions, 3×3 matrices.
 *
 * Modelled on x-io Technologies' Fusion (FusionMath.h): small unions passed and returned by
 * value, every function `static inline`, no state, no heap. Each operation is written as one
 * fixed sequence of IEEE single-precision operations (left to right, as the expression reads),
 * so a caller that replaces a hand-written loop with these gets the same bits, on the host and
 * on the Cortex-M4F alike (ISO C mode: no fused multiply-add contraction). Division stays a
 * division (no reciprocal or fast inverse square root, unlike Fusion), for the same reason.
 *
 * Conventions: quaternions [w x y z], Hamilton product, A(p ⊗ q) = A(p) A(q); a matrix is
 * row-major (`array[row][column]`, `row[i]` the i-th row as a vector).
 *
 * Names: om_ (ORAC maths), then the type the function works on (om_vec3_, om_quat_, om_mat3_) and the
 * operation (om_mat3_multiply_vec3: a matrix times a vector). The estimators' public types take these by
 * value where they carry vectors (attitude.h: att_triad_calibration, att_observation, att_calibrate), so an
 * app fills them without copying arrays.
 */
#ifndef ORAC_MATH_H
#define ORAC_MATH_H

#include <math.h>
#include <stdbool.h>
#include <string.h>

/* Always inlined where the compiler allows: at -Os GCC otherwise keeps many as out-of-line functions, and
 * every by-value union then travels through stack memory (measured on the oar attitude image: +1.8 KB of
 * worst-case stack, +2.2 KB of flash). */
#if defined(__GNUC__)
#define OM_INLINE static inline __attribute__((always_inline))
#else
#define OM_INLINE static inline
#endif

typedef union om_vec3 {
    float array[3];
    struct {
        float x, y, z;
    } axis;
} om_vec3;

typedef union om_quat {
    float array[4];
    struct {
        float w, x, y, z;
    } element;
} om_quat;

typedef union om_mat3 {
    float array[3][3];
    om_vec3 row[3];
} om_mat3;

/* ---- 3-vectors ------------------------------------------------------------------------------- */

OM_INLINE om_vec3 om_vec3_make(float x, float y, float z)
{
    om_vec3 v = {.array = {x, y, z}};
    return v;
}

OM_INLINE om_vec3 om_vec3_zero(void)
{
    return om_vec3_make(0.0f, 0.0f, 0.0f);
}

/* From / into a plain float[3] (the estimators' public structs). */
OM_INLINE om_vec3 om_vec3_load(const float a[3])
{
    return om_vec3_make(a[0], a[1], a[2]);
}

OM_INLINE void om_vec3_store(om_vec3 v, float out[3])
{
    out[0] = v.array[0];
    out[1] = v.array[1];
    out[2] = v.array[2];
}

OM_INLINE om_vec3 om_vec3_add(om_vec3 a, om_vec3 b)
{
    return om_vec3_make(a.array[0] + b.array[0], a.array[1] + b.array[1], a.array[2] + b.array[2]);
}

OM_INLINE om_vec3 om_vec3_subtract(om_vec3 a, om_vec3 b)
{
    return om_vec3_make(a.array[0] - b.array[0], a.array[1] - b.array[1], a.array[2] - b.array[2]);
}

/* v · s, element by element (v_i × s). */
OM_INLINE om_vec3 om_vec3_scale(om_vec3 v, float s)
{
    return om_vec3_make(v.array[0] * s, v.array[1] * s, v.array[2] * s);
}

/* v / s, element by element (a true division, not v × (1/s)). */
OM_INLINE om_vec3 om_vec3_divide(om_vec3 v, float s)
{
    return om_vec3_make(v.array[0] / s, v.array[1] / s, v.array[2] / s);
}

OM_INLINE float om_vec3_dot(om_vec3 a, om_vec3 b)
{
    return a.array[0] * b.array[0] + a.array[1] * b.array[1] + a.array[2] * b.array[2];
}

OM_INLINE om_vec3 om_vec3_cross(om_vec3 a, om_vec3 b)
{
    return om_vec3_make(a.array[1] * b.array[2] - a.array[2] * b.array[1],
                        a.array[2] * b.array[0] - a.array[0] * b.array[2],
                        a.array[0] * b.array[1] - a.array[1] * b.array[0]);
}

OM_INLINE float om_vec3_norm(om_vec3 v)
{
    return sqrtf(om_vec3_dot(v, v));
}

OM_INLINE bool om_vec3_is_finite(om_vec3 v)
{
    return isfinite(v.array[0]) && isfinite(v.array[1]) && isfinite(v.array[2]);
}

/* ---- 3×3 matrices ------------------------------------------------------------------------------ */

/* From a plain float[3][3] (row-major; taken as void * because C before C23 does not convert float[3][3]
 * to const float[3][3]). */
OM_INLINE om_mat3 om_mat3_load(const void *m)
{
    om_mat3 r;
    memcpy(r.array, m, sizeof r.array);
    return r;
}

OM_INLINE void om_mat3_store(om_mat3 m, float out[3][3])
{
    memcpy(out, m.array, sizeof m.array);
}

/* The matrix whose columns are c0, c1, c2. */
OM_INLINE om_mat3 om_mat3_from_columns(om_vec3 c0, om_vec3 c1, om_vec3 c2)
{
    om_mat3 r;
    for (int i = 0; i < 3; i++) {
        r.row[i] = om_vec3_make(c0.array[i], c1.array[i], c2.array[i]);
    }
    return r;
}

OM_INLINE om_vec3 om_mat3_column(om_mat3 m, int j)
{
    return om_vec3_make(m.array[0][j], m.array[1][j], m.array[2][j]);
}

/* [v]×: [v]× u = v × u. */
OM_INLINE om_mat3 om_mat3_skew(om_vec3 v)
{
    om_mat3 r = {.array = {{0.0f, -v.array[2], v.array[1]},
                           {v.array[2], 0.0f, -v.array[0]},
                           {-v.array[1], v.array[0], 0.0f}}};
    return r;
}

/* M v. */
OM_INLINE om_vec3 om_mat3_multiply_vec3(om_mat3 m, om_vec3 v)
{
    return om_vec3_make(om_vec3_dot(m.row[0], v), om_vec3_dot(m.row[1], v), om_vec3_dot(m.row[2], v));
}

/* Mᵀ v. */
OM_INLINE om_vec3 om_mat3_transpose_multiply_vec3(om_mat3 m, om_vec3 v)
{
    return om_vec3_make(om_vec3_dot(om_mat3_column(m, 0), v), om_vec3_dot(om_mat3_column(m, 1), v),
                        om_vec3_dot(om_mat3_column(m, 2), v));
}

/* A B. */
OM_INLINE om_mat3 om_mat3_multiply(om_mat3 a, om_mat3 b)
{
    om_mat3 r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.array[i][j] = om_vec3_dot(a.row[i], om_mat3_column(b, j));
        }
    }
    return r;
}

/* A Bᵀ. */
OM_INLINE om_mat3 om_mat3_multiply_transpose(om_mat3 a, om_mat3 b)
{
    om_mat3 r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.array[i][j] = om_vec3_dot(a.row[i], b.row[j]);
        }
    }
    return r;
}

/* u vᵀ. */
OM_INLINE om_mat3 om_mat3_outer(om_vec3 u, om_vec3 v)
{
    om_mat3 r;
    for (int i = 0; i < 3; i++) {
        r.row[i] = om_vec3_scale(v, u.array[i]);
    }
    return r;
}

OM_INLINE om_mat3 om_mat3_add(om_mat3 a, om_mat3 b)
{
    om_mat3 r;
    for (int i = 0; i < 3; i++) {
        r.row[i] = om_vec3_add(a.row[i], b.row[i]);
    }
    return r;
}

/* ---- quaternions ------------------------------------------------------------------------------ */

OM_INLINE om_quat om_quat_make(float w, float x, float y, float z)
{
    om_quat q = {.array = {w, x, y, z}};
    return q;
}

OM_INLINE om_quat om_quat_identity(void)
{
    return om_quat_make(1.0f, 0.0f, 0.0f, 0.0f);
}

OM_INLINE om_quat om_quat_load(const float q[4])
{
    return om_quat_make(q[0], q[1], q[2], q[3]);
}

OM_INLINE void om_quat_store(om_quat q, float out[4])
{
    memcpy(out, q.array, sizeof q.array);
}

/* (w, v): the quaternion with scalar part w and vector part v (not normalised). */
OM_INLINE om_quat om_quat_from_scalar_vector(float w, om_vec3 v)
{
    return om_quat_make(w, v.array[0], v.array[1], v.array[2]);
}

/* p ⊗ q (Hamilton). */
OM_INLINE om_quat om_quat_multiply(om_quat p, om_quat q)
{
    float pw = p.array[0], px = p.array[1], py = p.array[2], pz = p.array[3];
    float w = q.array[0], x = q.array[1], y = q.array[2], z = q.array[3];
    return om_quat_make(pw * w - px * x - py * y - pz * z, pw * x + px * w + py * z - pz * y,
                        pw * y - px * z + py * w + pz * x, pw * z + px * y - py * x + pz * w);
}

/* Unit length with w ≥ 0 (q and −q are the same rotation). */
OM_INLINE om_quat om_quat_canonical(om_quat q)
{
    float n = sqrtf(q.array[0] * q.array[0] + q.array[1] * q.array[1] + q.array[2] * q.array[2] +
                    q.array[3] * q.array[3]);
    float s = (q.array[0] < 0.0f) ? -1.0f / n : 1.0f / n;
    return om_quat_make(q.array[0] * s, q.array[1] * s, q.array[2] * s, q.array[3] * s);
}

/* A(q) for a unit quaternion: A = (w² − vᵀv) I + 2 v vᵀ + 2 w [v]×. */
OM_INLINE om_mat3 om_quat_to_mat3(om_quat q)
{
    float w = q.array[0], x = q.array[1], y = q.array[2], z = q.array[3];
    om_mat3 m = {.array = {{w * w + x * x - y * y - z * z, 2.0f * (x * y - w * z), 2.0f * (x * z + w * y)},
                           {2.0f * (x * y + w * z), w * w - x * x + y * y - z * z, 2.0f * (y * z - w * x)},
                           {2.0f * (x * z - w * y), 2.0f * (y * z + w * x), w * w - x * x - y * y + z * z}}};
    return m;
}

/* The quaternion of a rotation matrix by Shepperd's method (the largest of w², x², y², z² picks the
 * well-conditioned formula); unit length only as far as m is orthonormal. */
OM_INLINE om_quat om_mat3_to_quat(om_mat3 r)
{
    float(*m)[3] = r.array;
    float trace = m[0][0] + m[1][1] + m[2][2];
    if ((trace >= m[0][0]) && (trace >= m[1][1]) && (trace >= m[2][2])) {
        float s = 2.0f * sqrtf(fmaxf(1.0f + trace, 0.0f));
        return om_quat_make(0.25f * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s);
    }
    if ((m[0][0] >= m[1][1]) && (m[0][0] >= m[2][2])) {
        float s = 2.0f * sqrtf(fmaxf(1.0f + m[0][0] - m[1][1] - m[2][2], 0.0f));
        return om_quat_make((m[2][1] - m[1][2]) / s, 0.25f * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s);
    }
    if (m[1][1] >= m[2][2]) {
        float s = 2.0f * sqrtf(fmaxf(1.0f - m[0][0] + m[1][1] - m[2][2], 0.0f));
        return om_quat_make((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25f * s, (m[1][2] + m[2][1]) / s);
    }
    float s = 2.0f * sqrtf(fmaxf(1.0f - m[0][0] - m[1][1] + m[2][2], 0.0f));
    return om_quat_make((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25f * s);
}

#endif /* ORAC_MATH_H */
