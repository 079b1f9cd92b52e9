/*
 * ORAC estimators: foot-plate (stretcher) loads by least squares over the
 * calibrated 6×4 coefficient matrix (Williams 2001, §3.4-3.9).
 *
 * Each of the six half-bridge channels responds linearly to the normal force
 * F, its moments F·x and F·y, and the shear S (eq. 3.12):
 *
 *     V_j − o_j = F C_fj + (F x) C_xj + (F y) C_yj + S C_sj,   j = 1..6
 *
 * i.e. V − o = C u with u = [F, F x, F y, S]ᵀ and C the 6×4 matrix whose
 * columns the calibration fits (eq. 3.16; orac calibrate stretcher). The
 * estimate is the least-squares solution (eq. 3.20)
 *
 *     u = (CᵀC)⁻¹ Cᵀ (V − o) = P (V − o),
 *
 * with P, the 4×6 pseudo-inverse, prepared once per coefficient set by
 * sl_prepare() and applied per sample as 24 multiply-adds. The centre of
 * force is x = (F x)/F, y = (F y)/F, undefined as F → 0 (§3.7): it is
 * reported only when |F| exceeds a threshold.
 *
 * Directional shear (§3.9.2): the channels respond differently to loads of
 * either sense, so two sets are calibrated, one for push (F >= 0, the drive)
 * and one for pull (F < 0, the rower pulling on the foot straps); the
 * sample is solved with the set matching the sign of the normal force.
 *
 * Conditioning: P is built from the column-scaled normal matrix (each column
 * of C scaled to unit length, so the four columns' different units do not
 * matter) by Cholesky factorisation; a set whose scaled normal matrix has a
 * 1-norm condition number above SL_CONDITION_MAX, or a non-positive pivot, is
 * refused as singular (thesis Tables 3.4/3.5: the shear column is the one
 * that is nearly dependent on the others).
 *
 * Precision: double (prepared once; 24 + 24 multiply-adds per sample).
 * Memory: sizeof(sl_set) = 49 doubles + flag; no heap.
 */
#ifndef ORAC_STRETCHER_LSQ_H
#define ORAC_STRETCHER_LSQ_H

#include <stdbool.h>

#define SL_CHANNELS 6
#define SL_UNKNOWNS 4
#define SL_CONDITION_MAX 1e8

enum sl_result {
    SL_OK = 0,
    SL_ERR_SINGULAR = -1, /* the coefficient matrix has (nearly) dependent or zero columns */
    SL_ERR_ARGUMENT = -2, /* NULL, or a non-finite value */
    SL_ERR_NOT_READY = -3 /* the coefficient set was not prepared (or was refused) */
};

/* The calibrated matrix C: rows channels 1..6, columns [C_f, C_x, C_y, C_s]. */
typedef struct sl_coefficients {
    double c[SL_CHANNELS][SL_UNKNOWNS];
} sl_coefficients;

typedef struct sl_set {
    double c[SL_CHANNELS][SL_UNKNOWNS];    /* the calibrated matrix C */
    double pinv[SL_UNKNOWNS][SL_CHANNELS]; /* P = (CᵀC)⁻¹Cᵀ */
    double condition;                      /* 1-norm condition of the column-scaled CᵀC */
    bool ready;
} sl_set;

typedef struct sl_estimate {
    double normal_force;   /* F, in the unit of the calibration loads */
    double moment_x;       /* F x */
    double moment_y;       /* F y */
    double shear_force;    /* S */
    double x;              /* centre of force, only when cof_valid (else 0) */
    double y;
    double residual_rms_v; /* rms of V − o − C u over the six channels: how well the model explains the sample */
    bool cof_valid;        /* |F| > threshold */
    bool pull;             /* solved with the pull set */
} sl_estimate;

/*
 * Copy the coefficients into set and prepare its pseudo-inverse. SL_OK, SL_ERR_ARGUMENT
 * (NULL or non-finite), SL_ERR_SINGULAR (set->condition says how badly);
 * on failure set->ready is false. Cost: ~300 multiply-adds; call at
 * configuration, never per sample. Memory: ~400 B of stack.
 */
int sl_prepare(sl_set *set, const sl_coefficients *coefficients);

/*
 * u = P (v − offsets) with one set, no choice of sense. SL_OK or SL_ERR_NOT_READY/_ARGUMENT.
 */
int sl_solve(const sl_set *set, const double v[SL_CHANNELS], const double offsets[SL_CHANNELS],
             double cof_threshold, sl_estimate *out);

/*
 * Solve with the push set; if its normal force is negative, solve again with
 * the pull set and keep that when its normal force is negative too (near
 * zero the two may disagree: the result with the smaller residual is kept).
 * Either set may be NULL/unready (then only the other is used). Returns SL_OK,
 * SL_ERR_NOT_READY (neither set ready) or SL_ERR_ARGUMENT (NULL, non-finite v).
 */
int sl_estimate_directional(const sl_set *push, const sl_set *pull, const double v[SL_CHANNELS],
                            const double offsets[SL_CHANNELS], double cof_threshold, sl_estimate *out);

#endif /* ORAC_STRETCHER_LSQ_H */
