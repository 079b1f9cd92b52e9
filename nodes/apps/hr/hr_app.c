#include "hr_app.h"

#include "co_app.h"

static void configure(void *context)
{
    hr_app *app = context;
    const struct od_hr_heart_configuration *c = &od_hr.ram.heart_configuration;
    hb_settings settings = {
        .minimum_interval_s = (double)c->minimum_interval,
        .maximum_interval_s = (double)c->maximum_interval,
        .maximum_change = (double)c->maximum_change,
        .beat_timeout_s = (double)c->beat_timeout,
        .sample_period_us = c->sample_period,
    };
    if (hb_configure(&app->estimator, &settings) != HB_OK) {
        app->err.configuration++;
    }
}

static void sample_sync(void *context, uint8_t counter, co_time_us rx_time_us)
{
    hr_app *app = context;
    (void)rx_time_us;
    struct od_hr_heart_sample *sample = &od_hr.ram.heart_sample;
    int32_t count = 0;
    int32_t age_us = -1;
    int input = (app->inputs.read != NULL) ? app->inputs.read(app->inputs.context, &count, &age_us) : HR_INPUT_ABSENT;
    uint8_t status = 0;
    sample->sync_counter = counter;
    if ((input != HR_INPUT_OK) || !app->estimator.configured) {
        status |= OD_HR_HR_STATUS_SENSOR_ABSENT;
        hb_reset(&app->estimator);
        sample->heart_rate = 0;
        sample->beat_interval = 0;
        app->err.sensor_absent++;
    } else {
        hb_output out;
        hb_update(&app->estimator, count, age_us, &out);
        bool saturated = false;
        sample->heart_rate = od_hr_encode_heart_sample_heart_rate(out.rate_per_min, &saturated);
        sample->beat_interval = od_hr_encode_heart_sample_beat_interval(out.interval_s, &saturated);
        sample->beats_accepted = (uint16_t)(out.accepted & 0xFFFFu);
        sample->beats_rejected = (uint16_t)(out.rejected & 0xFFFFu);
        if ((out.flags & HB_NO_BEAT_YET) != 0u) {
            status |= OD_HR_HR_STATUS_SENSOR_ABSENT;
        }
        if ((out.flags & HB_REJECTED) != 0u) {
            status |= OD_HR_HR_STATUS_INTERVAL_REJECTED;
        }
        if ((out.flags & HB_NEW_BEAT) != 0u) {
            status |= OD_HR_HR_STATUS_NEW_BEAT;
        }
        if ((out.flags & HB_TIMEOUT) != 0u) {
            status |= OD_HR_HR_STATUS_BEAT_TIMEOUT;
        }
        if (saturated) {
            status |= OD_HR_HR_STATUS_SATURATED;
            app->err.saturated++;
        }
    }
    sample->status = status;
}

static void reset(void *context)
{
    hr_app *app = context;
    hb_reset(&app->estimator);
}

static const co_app_class hr_class = CO_APP_CLASS(hr_app, od_hr_dictionary, sample_sync, configure, reset);

int hr_app_init(hr_app *app, const co_port *port, const hr_inputs *inputs, uint8_t node_id)
{
    return co_app_node_init(&hr_class, app, port, inputs, node_id);
}
