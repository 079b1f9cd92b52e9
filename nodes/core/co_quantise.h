/*
 * ORAC core: a physical value into a PDO field (the generated od_<kind>_encode_<object>_<entry>() of every
 * scaled field call this with the field's scale and its type's limits).
 */
#ifndef ORAC_CO_QUANTISE_H
#define ORAC_CO_QUANTISE_H

#include <stdbool.h>
#include <stdint.h>

/*
 * value / scale rounded to the nearest integer (halves away from zero), clipped to [lo, hi]. NaN gives 0,
 * a value beyond a limit (infinities too) the limit; both set *clipped (a value that rounds onto a limit
 * does not; *clipped is never cleared, so one flag can collect a whole sample). Cost: one division.
 */
static inline int32_t co_quantise(double value, double scale, int32_t lo, int32_t hi, bool *clipped)
{
    double counts = value / scale;
    if (counts != counts) {
        *clipped = true;
        return 0;
    }
    if (counts >= (double)hi) {
        *clipped = *clipped || (counts > (double)hi);
        return hi;
    }
    if (counts <= (double)lo) {
        *clipped = *clipped || (counts < (double)lo);
        return lo;
    }
    return (int32_t)((counts >= 0.0) ? (counts + 0.5) : (counts - 0.5));
}

#endif /* ORAC_CO_QUANTISE_H */
