#include "stretcher_channel.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

int stretcher_channel_configure(stretcher_channel *channel, const stretcher_settings *settings)
{
    if ((channel == NULL) || (settings == NULL)) {
        return STRETCHER_ERR_SETTINGS;
    }
    memset(channel, 0, sizeof *channel);
    channel->settings = *settings;
    const stretcher_settings *s = settings;
    if (!(s->sample_period_s > 0.0) || !(s->lsb_v > 0.0) || !(s->force_range_n > 0.0) ||
        !(s->cof_threshold_n >= 0.0)) {
        return STRETCHER_ERR_SETTINGS;
    }
    for (int j = 0; j < SL_CHANNELS; j++) {
        if (aa_configure(&channel->filter[j], 1.0 / s->sample_period_s, s->cutoff_hz) != AA_OK) {
            return STRETCHER_ERR_SETTINGS;
        }
    }
    int push = sl_prepare(&channel->push, &s->push);
    int pull = sl_prepare(&channel->pull, &s->pull);
    if ((push != SL_OK) && (pull != SL_OK)) {
        return STRETCHER_ERR_SINGULAR;
    }
    channel->configured = true;
    return STRETCHER_OK;
}

void stretcher_channel_sample(stretcher_channel *channel, const int32_t codes[SL_CHANNELS], stretcher_output *out)
{
    memset(out, 0, sizeof *out);
    const stretcher_settings *s = &channel->settings;
    if (!channel->configured) {
        out->status = STRETCHER_NOT_CALIBRATED;
        return;
    }
    if (codes == NULL) {
        for (int j = 0; j < SL_CHANNELS; j++) {
            aa_reset(&channel->filter[j]);
        }
        out->status = STRETCHER_SENSOR_ABSENT;
        return;
    }
    bool saturated = false;
    for (int j = 0; j < SL_CHANNELS; j++) {
        if ((codes[j] >= STRETCHER_CODE_MAX) || (codes[j] <= STRETCHER_CODE_MIN)) {
            saturated = true;
            aa_reset(&channel->filter[j]); /* rail values must not leak into later samples */
        } else {
            out->volts[j] = aa_process(&channel->filter[j], (double)codes[j] * s->lsb_v);
        }
    }
    if (saturated) {
        out->status = STRETCHER_SATURATED;
        memset(out->volts, 0, sizeof out->volts);
        return;
    }
    sl_estimate estimate;
    if (sl_estimate_directional(&channel->push, &channel->pull, out->volts, s->offsets_v, s->cof_threshold_n,
                                &estimate) != SL_OK) {
        out->status = STRETCHER_NOT_CALIBRATED;
        return;
    }
    uint8_t status = 0;
    if (!(fabs(estimate.normal_force) <= s->force_range_n)) {
        out->status = STRETCHER_OUT_OF_RANGE;
        return;
    }
    if (!estimate.cof_valid) {
        status |= STRETCHER_COF_UNDEFINED;
    }
    if (estimate.pull) {
        status |= STRETCHER_PULL;
    }
    if (estimate.residual_rms_v > STRETCHER_POOR_FIT_V) {
        status |= STRETCHER_POOR_FIT;
    }
    out->estimate = estimate;
    out->status = status;
}
