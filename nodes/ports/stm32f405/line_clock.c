/* The bridge's clock carried into the image's: see line_clock.h. */
#include "line_clock.h"

void line_clock_init(line_clock *clock) { *clock = (line_clock){0}; }

uint32_t line_clock_sample(line_clock *clock, uint32_t local_us, uint32_t bridge_us)
{
    uint32_t sample = local_us - bridge_us;
    clock->samples++;
    if (!clock->valid) {
        clock->valid = true;
        clock->offset_us = sample;
        clock->risen_to = local_us;
        return 0;
    }
    uint32_t rise = (local_us - clock->risen_to) / LINE_CLOCK_RISE_DIVISOR;
    clock->offset_us += rise;
    clock->risen_to += rise * LINE_CLOCK_RISE_DIVISOR;
    int32_t below = (int32_t)(clock->offset_us - sample);
    if (below > 0) {
        clock->offset_us = sample; /* a shorter transit: the minimum moves down */
    }
    clock->steady = (below > (int32_t)LINE_CLOCK_SETTLE_US) ? 0u : clock->steady + 1u;
    return sample - clock->offset_us;
}

bool line_clock_settled(const line_clock *clock)
{
    return (clock->samples >= LINE_CLOCK_SETTLE_SAMPLES) && (clock->steady >= LINE_CLOCK_SETTLE_STEADY);
}
