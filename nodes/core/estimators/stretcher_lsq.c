#include "stretcher_lsq.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* 1-norm of a symmetric 4×4 matrix. */
static double norm1(double a[SL_UNKNOWNS][SL_UNKNOWNS])
{
    double best = 0.0;
    for (int j = 0; j < SL_UNKNOWNS; j++) {
        double sum = 0.0;
        for (int i = 0; i < SL_UNKNOWNS; i++) {
            sum += fabs(a[i][j]);
        }
        best = (sum > best) ? sum : best;
    }
    return best;
}

/* Inverse of a symmetric positive definite 4×4 matrix by Cholesky (g = L Lᵀ). -1 on a non-positive pivot. */
static int spd_inverse(double g[SL_UNKNOWNS][SL_UNKNOWNS], double inverse[SL_UNKNOWNS][SL_UNKNOWNS])
{
    double l[SL_UNKNOWNS][SL_UNKNOWNS] = {{0.0}};
    for (int j = 0; j < SL_UNKNOWNS; j++) {
        double d = g[j][j];
        for (int k = 0; k < j; k++) {
            d -= l[j][k] * l[j][k];
        }
        if (!(d > 1e-300)) {
            return -1;
        }
        l[j][j] = sqrt(d);
        for (int i = j + 1; i < SL_UNKNOWNS; i++) {
            double s = g[i][j];
            for (int k = 0; k < j; k++) {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / l[j][j];
        }
    }
    /* columns of the inverse: solve L Lᵀ x = e_c */
    for (int c = 0; c < SL_UNKNOWNS; c++) {
        double y[SL_UNKNOWNS];
        for (int i = 0; i < SL_UNKNOWNS; i++) {
            double s = (i == c) ? 1.0 : 0.0;
            for (int k = 0; k < i; k++) {
                s -= l[i][k] * y[k];
            }
            y[i] = s / l[i][i];
        }
        for (int i = SL_UNKNOWNS - 1; i >= 0; i--) {
            double s = y[i];
            for (int k = i + 1; k < SL_UNKNOWNS; k++) {
                s -= l[k][i] * inverse[k][c];
            }
            inverse[i][c] = s / l[i][i];
        }
    }
    return 0;
}

int sl_prepare(sl_set *set, const sl_coefficients *coefficients)
{
    if ((set == NULL) || (coefficients == NULL)) {
        return SL_ERR_ARGUMENT;
    }
    const sl_coefficients copy = *coefficients; /* coefficients may alias set->c */
    const double (*c)[SL_UNKNOWNS] = copy.c;
    memset(set, 0, sizeof *set);
    double scale[SL_UNKNOWNS];
    for (int k = 0; k < SL_UNKNOWNS; k++) {
        double sum = 0.0;
        for (int j = 0; j < SL_CHANNELS; j++) {
            if (!isfinite(c[j][k])) {
                return SL_ERR_ARGUMENT;
            }
            set->c[j][k] = c[j][k];
            sum += c[j][k] * c[j][k];
        }
        if (!(sum > 0.0)) {
            set->condition = INFINITY; /* a zero column: that load is invisible to every channel */
            return SL_ERR_SINGULAR;
        }
        scale[k] = 1.0 / sqrt(sum);
    }
    /* G = (C D)ᵀ (C D), unit diagonal */
    double g[SL_UNKNOWNS][SL_UNKNOWNS];
    for (int a = 0; a < SL_UNKNOWNS; a++) {
        for (int b = 0; b < SL_UNKNOWNS; b++) {
            double s = 0.0;
            for (int j = 0; j < SL_CHANNELS; j++) {
                s += c[j][a] * c[j][b];
            }
            g[a][b] = s * scale[a] * scale[b];
        }
    }
    double g_inverse[SL_UNKNOWNS][SL_UNKNOWNS];
    if (spd_inverse(g, g_inverse) != 0) {
        set->condition = INFINITY;
        return SL_ERR_SINGULAR;
    }
    set->condition = norm1(g) * norm1(g_inverse);
    if (!(set->condition <= SL_CONDITION_MAX)) {
        return SL_ERR_SINGULAR;
    }
    /* P = D G⁻¹ (C D)ᵀ = (CᵀC)⁻¹ Cᵀ */
    for (int a = 0; a < SL_UNKNOWNS; a++) {
        for (int j = 0; j < SL_CHANNELS; j++) {
            double s = 0.0;
            for (int b = 0; b < SL_UNKNOWNS; b++) {
                s += g_inverse[a][b] * c[j][b] * scale[b];
            }
            set->pinv[a][j] = scale[a] * s;
        }
    }
    set->ready = true;
    return SL_OK;
}

int sl_solve(const sl_set *set, const double v[SL_CHANNELS], const double offsets[SL_CHANNELS],
             double cof_threshold, sl_estimate *out)
{
    if ((set == NULL) || (v == NULL) || (offsets == NULL) || (out == NULL)) {
        return SL_ERR_ARGUMENT;
    }
    memset(out, 0, sizeof *out);
    if (!set->ready) {
        return SL_ERR_NOT_READY;
    }
    double d[SL_CHANNELS];
    for (int j = 0; j < SL_CHANNELS; j++) {
        d[j] = v[j] - offsets[j];
        if (!isfinite(d[j])) {
            return SL_ERR_ARGUMENT;
        }
    }
    double u[SL_UNKNOWNS];
    for (int a = 0; a < SL_UNKNOWNS; a++) {
        double s = 0.0;
        for (int j = 0; j < SL_CHANNELS; j++) {
            s += set->pinv[a][j] * d[j];
        }
        u[a] = s; /* eq. 3.20 */
    }
    double squares = 0.0;
    for (int j = 0; j < SL_CHANNELS; j++) {
        double r = d[j];
        for (int a = 0; a < SL_UNKNOWNS; a++) {
            r -= set->c[j][a] * u[a];
        }
        squares += r * r;
    }
    out->normal_force = u[0];
    out->moment_x = u[1];
    out->moment_y = u[2];
    out->shear_force = u[3];
    out->residual_rms_v = sqrt(squares / (double)SL_CHANNELS);
    out->cof_valid = fabs(u[0]) > cof_threshold;
    if (out->cof_valid) {
        out->x = u[1] / u[0]; /* §3.7: x = (F x) / F */
        out->y = u[2] / u[0];
    }
    return SL_OK;
}

int sl_estimate_directional(const sl_set *push, const sl_set *pull, const double v[SL_CHANNELS],
                            const double offsets[SL_CHANNELS], double cof_threshold, sl_estimate *out)
{
    if ((v == NULL) || (offsets == NULL) || (out == NULL)) {
        return SL_ERR_ARGUMENT;
    }
    bool push_ready = (push != NULL) && push->ready;
    bool pull_ready = (pull != NULL) && pull->ready;
    if (!push_ready && !pull_ready) {
        memset(out, 0, sizeof *out);
        return SL_ERR_NOT_READY;
    }
    if (!pull_ready) {
        return sl_solve(push, v, offsets, cof_threshold, out);
    }
    if (!push_ready) {
        int result = sl_solve(pull, v, offsets, cof_threshold, out);
        out->pull = true;
        return result;
    }
    int result = sl_solve(push, v, offsets, cof_threshold, out);
    if ((result != SL_OK) || (out->normal_force >= 0.0)) {
        return result;
    }
    sl_estimate pulled;
    result = sl_solve(pull, v, offsets, cof_threshold, &pulled);
    if (result != SL_OK) {
        return result;
    }
    pulled.pull = true;
    if ((pulled.normal_force < 0.0) || (pulled.residual_rms_v < out->residual_rms_v)) {
        *out = pulled;
    }
    return SL_OK;
}
