#include "antialias.h"

#include <math.h>
#include <stddef.h>

#define AA_PI 3.14159265358979323846
#define AA_SQRT2 1.41421356237309504880

int aa_configure(aa_filter *filter, double sample_rate_hz, double cutoff_hz)
{
    if (filter == NULL) {
        return AA_ERR_ARGUMENT;
    }
    filter->configured = false;
    filter->pass_through = false;
    filter->initialised = false;
    if (!isfinite(sample_rate_hz) || !isfinite(cutoff_hz) || (sample_rate_hz <= 0.0) || (cutoff_hz < 0.0) ||
        (cutoff_hz >= 0.5 * sample_rate_hz)) {
        return AA_ERR_ARGUMENT;
    }
    if (cutoff_hz == 0.0) {
        filter->pass_through = true;
        filter->configured = true;
        return AA_OK;
    }
    double k = tan(AA_PI * cutoff_hz / sample_rate_hz);
    double k2 = k * k;
    double n = 1.0 / (1.0 + AA_SQRT2 * k + k2);
    filter->b0 = k2 * n;
    filter->b1 = 2.0 * filter->b0;
    filter->b2 = filter->b0;
    filter->a1 = 2.0 * (k2 - 1.0) * n;
    filter->a2 = (1.0 - AA_SQRT2 * k + k2) * n;
    filter->configured = true;
    return AA_OK;
}

void aa_reset(aa_filter *filter)
{
    if (filter != NULL) {
        filter->initialised = false;
        filter->s1 = 0.0;
        filter->s2 = 0.0;
    }
}

double aa_process(aa_filter *filter, double x)
{
    if ((filter == NULL) || !filter->configured || filter->pass_through) {
        return x;
    }
    if (!isfinite(x)) {
        aa_reset(filter);
        return x;
    }
    if (!filter->initialised) {
        /* steady state of a constant input x (DC gain is 1): y = x, and
         * s1 = y − b0 x, s2 = b2 x − a2 y from the update equations below */
        filter->s1 = x - filter->b0 * x;
        filter->s2 = filter->b2 * x - filter->a2 * x;
        filter->initialised = true;
        return x;
    }
    double y = filter->b0 * x + filter->s1;
    filter->s1 = filter->b1 * x - filter->a1 * y + filter->s2;
    filter->s2 = filter->b2 * x - filter->a2 * y;
    return y;
}
