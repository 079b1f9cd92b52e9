#include "quadratic_force.h"

#include <math.h>
#include <stddef.h>

int qf_check(const qf_calibration *calibration)
{
    if (calibration == NULL) {
        return QF_ERR_ARGUMENT;
    }
    const qf_calibration *c = calibration;
    if (!isfinite(c->c0_v) || !isfinite(c->c1_v_per_n) || !isfinite(c->c2_v_per_n2) ||
        !isfinite(c->calibrated_max_n) || (c->c1_v_per_n <= 0.0) || (c->calibrated_max_n <= 0.0)) {
        return QF_ERR_ARGUMENT;
    }
    /* dV/df is linear in f, so checking both ends of [0, max] covers the range */
    if (qf_sensitivity(c, c->calibrated_max_n) <= 0.0) {
        return QF_ERR_ARGUMENT;
    }
    return QF_OK;
}

double qf_sensitivity(const qf_calibration *calibration, double force_n)
{
    return calibration->c1_v_per_n + 2.0 * calibration->c2_v_per_n2 * force_n;
}

int qf_force(const qf_calibration *calibration, double volts, double *force_n)
{
    if ((calibration == NULL) || (force_n == NULL)) {
        return QF_ERR_ARGUMENT;
    }
    *force_n = 0.0;
    if (!isfinite(volts)) {
        return QF_ERR_ARGUMENT;
    }
    const double c1 = calibration->c1_v_per_n;
    const double dv = volts - calibration->c0_v;
    const double discriminant = c1 * c1 + 4.0 * calibration->c2_v_per_n2 * dv;
    if (!(discriminant >= 0.0)) {
        return QF_NO_ROOT;
    }
    const double denominator = c1 + sqrt(discriminant); /* > 0 for C1 > 0 */
    if (!(denominator > 0.0)) {
        return QF_NO_ROOT;
    }
    const double f = 2.0 * dv / denominator; /* eq. 2.3, positive root, rationalised */
    *force_n = f;
    return ((f < 0.0) || (f > calibration->calibrated_max_n)) ? QF_EXTRAPOLATED : QF_OK;
}

int qf_tare_start(qf_tare *tare, uint32_t window_samples, double max_offset_n, double max_variation_n)
{
    if (tare == NULL) {
        return QF_ERR_ARGUMENT;
    }
    tare->count = 0;
    tare->sum_v = 0.0;
    tare->min_force_n = INFINITY;
    tare->max_force_n = -INFINITY;
    tare->window_samples = window_samples;
    tare->max_offset_n = max_offset_n;
    tare->max_variation_n = max_variation_n;
    if ((window_samples == 0u) || !(max_offset_n > 0.0) || !(max_variation_n > 0.0)) {
        tare->state = QF_TARE_REFUSED_SETTINGS;
        return QF_TARE_REFUSED_SETTINGS;
    }
    tare->state = QF_TARE_RUNNING;
    return QF_TARE_RUNNING;
}

int qf_tare_sample(qf_tare *tare, qf_calibration *calibration, double volts, bool usable)
{
    if ((tare == NULL) || (calibration == NULL)) {
        return QF_ERR_ARGUMENT;
    }
    if (tare->state != QF_TARE_RUNNING) {
        return tare->state;
    }
    double force = 0.0;
    int result = usable ? qf_force(calibration, volts, &force) : QF_ERR_ARGUMENT;
    if ((result != QF_OK) && (result != QF_EXTRAPOLATED)) {
        tare->state = QF_TARE_REFUSED_SENSOR;
        return tare->state;
    }
    if (force < tare->min_force_n) {
        tare->min_force_n = force;
    }
    if (force > tare->max_force_n) {
        tare->max_force_n = force;
    }
    if ((fabs(force) > tare->max_offset_n) || ((tare->max_force_n - tare->min_force_n) > tare->max_variation_n)) {
        tare->state = QF_TARE_REFUSED_LOADED;
        return tare->state;
    }
    tare->sum_v += volts;
    tare->count++;
    if (tare->count >= tare->window_samples) {
        double c0 = tare->sum_v / (double)tare->count; /* zero load: V = C0 (eq. 2.1 at f = 0) */
        tare->last_change_v = c0 - calibration->c0_v;
        calibration->c0_v = c0;
        tare->state = QF_TARE_DONE;
    }
    return tare->state;
}
