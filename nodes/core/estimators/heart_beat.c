#include "heart_beat.h"

#include <string.h>

#define CHANGE_REJECTIONS_MAX 3u

static bool finite(double v) { return (v == v) && (v - v == 0.0); }

int hb_configure(hb_state *state, const hb_settings *settings)
{
    if ((state == NULL) || (settings == NULL)) {
        return HB_ERR_ARGUMENT;
    }
    memset(state, 0, sizeof *state);
    const hb_settings *s = settings;
    if (!finite(s->minimum_interval_s) || !finite(s->maximum_interval_s) || !finite(s->maximum_change) ||
        !finite(s->beat_timeout_s) || (s->minimum_interval_s <= 0.0) ||
        (s->maximum_interval_s <= s->minimum_interval_s) || (s->maximum_change <= 0.0) ||
        (s->beat_timeout_s <= 0.0) || (s->sample_period_us == 0u)) {
        return HB_ERR_ARGUMENT;
    }
    state->settings = *settings;
    state->configured = true;
    return HB_OK;
}

void hb_reset(hb_state *state)
{
    hb_settings settings = state->settings;
    bool configured = state->configured;
    memset(state, 0, sizeof *state);
    state->settings = settings;
    state->configured = configured;
}

/* Judge the beat at beat_us against the reference; returns the flags it earns. */
static unsigned judge(hb_state *state, int64_t beat_us, bool doubled)
{
    const hb_settings *s = &state->settings;
    if (!state->have_reference) {
        state->have_reference = true;
        state->reference_us = beat_us;
        return 0;
    }
    double interval = (double)(beat_us - state->reference_us) * 1e-6;
    bool too_short = doubled || (interval < s->minimum_interval_s);
    bool too_long = interval > s->maximum_interval_s;
    bool changed = false;
    if (!too_short && !too_long && (state->interval_s > 0.0)) {
        double change = (interval - state->interval_s) / state->interval_s;
        changed = ((change > s->maximum_change) || (change < -s->maximum_change)) &&
                  (state->change_rejections < CHANGE_REJECTIONS_MAX);
    }
    if (too_short || too_long || changed) {
        state->rejected++;
        state->change_rejections = changed ? (state->change_rejections + 1u) : 0u;
        bool shorter = too_short || (changed && (interval < state->interval_s));
        if (!shorter) {
            state->reference_us = beat_us; /* a beat was missed: measure from this one */
        }
        return HB_REJECTED;
    }
    state->change_rejections = 0;
    state->interval_s = interval;
    state->reference_us = beat_us;
    state->accepted++;
    return HB_NEW_BEAT;
}

void hb_update(hb_state *state, int32_t beat_count, int32_t last_beat_age_us, hb_output *output)
{
    memset(output, 0, sizeof *output);
    if (!state->configured) {
        output->flags = HB_NO_BEAT_YET;
        return;
    }
    const hb_settings *s = &state->settings;
    int64_t now_us = state->sample_index * (int64_t)s->sample_period_us;
    state->sample_index++;
    unsigned flags = 0;
    if (last_beat_age_us >= 0) {
        int64_t beat_us = now_us - (int64_t)last_beat_age_us;
        if (!state->counting) {
            /* first reading: the latest beat is a reference, not yet an interval */
            state->counting = true;
            state->last_count = beat_count;
            flags |= judge(state, beat_us, false);
            state->last_beat_us = beat_us;
        } else if (beat_count != state->last_count) {
            bool doubled = (beat_count - state->last_count) != 1;
            state->last_count = beat_count;
            flags |= judge(state, beat_us, doubled);
            state->last_beat_us = beat_us;
        }
        if ((double)(now_us - state->last_beat_us) * 1e-6 > s->beat_timeout_s) {
            flags |= HB_TIMEOUT;
        }
    } else if ((double)now_us * 1e-6 > s->beat_timeout_s) {
        flags |= HB_TIMEOUT;
    }
    if (state->accepted == 0u) {
        flags |= HB_NO_BEAT_YET;
    }
    output->interval_s = state->interval_s;
    output->rate_per_min = (state->interval_s > 0.0) ? (60.0 / state->interval_s) : 0.0;
    output->accepted = state->accepted;
    output->rejected = state->rejected;
    output->flags = flags;
}
