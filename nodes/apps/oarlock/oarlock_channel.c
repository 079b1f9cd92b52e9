#include "oarlock_channel.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

int oarlock_channel_configure(oarlock_channel *channel, const oarlock_settings *settings)
{
    if ((channel == NULL) || (settings == NULL)) {
        return OARLOCK_ERR_SETTINGS;
    }
    memset(channel, 0, sizeof *channel);
    channel->settings = *settings;
    const oarlock_settings *s = settings;
    if (qf_check(&s->calibration) != QF_OK) {
        return OARLOCK_ERR_CALIBRATION;
    }
    if (!(s->sample_period_s > 0.0) || (s->adc_samples_per_sync < 1u) ||
        (s->adc_samples_per_sync > OARLOCK_ADC_SAMPLES_MAX) || !(s->bridge_lsb_v > 0.0) ||
        !(s->force_min_n < s->force_max_n)) {
        return OARLOCK_ERR_SETTINGS;
    }
    double adc_rate_hz = (double)s->adc_samples_per_sync / s->sample_period_s;
    if (aa_configure(&channel->filter, adc_rate_hz, s->cutoff_hz) != AA_OK) {
        return OARLOCK_ERR_SETTINGS;
    }
    channel->configured = true;
    return OARLOCK_OK;
}

int oarlock_channel_tare(oarlock_channel *channel)
{
    if (channel == NULL) {
        return QF_ERR_ARGUMENT;
    }
    const oarlock_settings *s = &channel->settings;
    channel->refusal_pending = !channel->configured;
    if (!channel->configured) {
        channel->tare.state = QF_TARE_REFUSED_SETTINGS;
        return QF_TARE_REFUSED_SETTINGS;
    }
    int state = qf_tare_start(&channel->tare, s->tare_window_samples, s->tare_max_offset_n, s->tare_max_variation_n);
    channel->refusal_pending = state != QF_TARE_RUNNING;
    return state;
}

static bool at_rail(int32_t code)
{
    return (code >= OARLOCK_CODE_MAX) || (code <= OARLOCK_CODE_MIN);
}

void oarlock_channel_sample(oarlock_channel *channel, const oarlock_input *input, oarlock_output *out)
{
    memset(out, 0, sizeof *out);
    const oarlock_settings *s = &channel->settings;
    uint8_t status = 0;
    bool tare_was_running = channel->tare.state == QF_TARE_RUNNING;

    if (!input->sweep_present || !s->sweep_enabled) {
        status |= OARLOCK_SWEEP_ABSENT;
    } else {
        out->sweep_deg = ((double)input->sweep_code - s->sweep_zero_code) * s->sweep_lsb_deg + s->sweep_offset_deg;
    }

    uint32_t count = (input->bridge_codes == NULL) ? 0u : input->bridge_count;
    count = (count > OARLOCK_ADC_SAMPLES_MAX) ? OARLOCK_ADC_SAMPLES_MAX : count;
    bool usable = false;
    double raw_v = 0.0;
    if (!channel->configured) {
        status |= OARLOCK_NOT_CALIBRATED;
    } else if (count == 0u) {
        status |= OARLOCK_SENSOR_ABSENT;
        aa_reset(&channel->filter); /* the next reading starts a fresh history */
    } else {
        bool saturated = false;
        double filtered = 0.0;
        for (uint32_t i = 0; i < count; i++) {
            int32_t code = input->bridge_codes[i];
            if (at_rail(code)) {
                saturated = true;
                aa_reset(&channel->filter); /* rail values must not leak into later samples */
                continue;
            }
            raw_v = (double)code * s->bridge_lsb_v;
            filtered = aa_process(&channel->filter, raw_v);
        }
        out->bridge_code = input->bridge_codes[count - 1u];
        if (saturated) {
            status |= OARLOCK_SATURATED;
        } else {
            usable = true;
            out->volts = filtered;
            double force = 0.0;
            int result = qf_force(&s->calibration, filtered, &force);
            if ((result == QF_NO_ROOT) || (result == QF_ERR_ARGUMENT) || (force < s->force_min_n) ||
                (force > s->force_max_n)) {
                status |= OARLOCK_OUT_OF_RANGE;
            } else {
                out->pin_force_n = force;
                if (result == QF_EXTRAPOLATED) {
                    status |= OARLOCK_EXTRAPOLATED;
                }
            }
        }
    }

    if (tare_was_running) {
        /* the tare sees the unfiltered voltage: its window average is the filter */
        int state = qf_tare_sample(&channel->tare, &channel->settings.calibration, raw_v, usable);
        if (state == QF_TARE_RUNNING) {
            status |= OARLOCK_TARING;
        } else if (state != QF_TARE_DONE) {
            status |= OARLOCK_TARE_REFUSED;
        }
    } else if (channel->refusal_pending) {
        status |= OARLOCK_TARE_REFUSED; /* refused at the command itself: flagged on the next sample */
    }
    channel->refusal_pending = false;
    out->status = status;
    out->tare_state = channel->tare.state;
}
