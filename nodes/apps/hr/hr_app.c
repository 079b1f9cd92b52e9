#include "hr_app.h"

#include <string.h>

static void configure(hr_app *app)
{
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

static uint16_t to_uint16(double value, double scale, bool *saturated)
{
    double counts = value / scale;
    if ((counts != counts) || (counts < 0.0)) {
        *saturated = true;
        return 0;
    }
    if (counts >= 65535.0) {
        *saturated = *saturated || (counts > 65535.0);
        return UINT16_MAX;
    }
    return (uint16_t)(counts + 0.5);
}

static void on_sync(void *context, co_node *node, uint8_t counter, co_time_us rx_time_us)
{
    hr_app *app = context;
    (void)node;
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
        sample->heart_rate = to_uint16(out.rate_per_min, OD_HR_SCALE_HEART_SAMPLE_HEART_RATE, &saturated);
        sample->beat_interval = to_uint16(out.interval_s, OD_HR_SCALE_HEART_SAMPLE_BEAT_INTERVAL, &saturated);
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

static void on_state(void *context, co_node *node, co_nmt_state previous, co_nmt_state current)
{
    hr_app *app = context;
    (void)node;
    (void)previous;
    if (current == CO_NMT_OPERATIONAL) {
        configure(app);
    }
}

static void on_reset_application(void *context, co_node *node)
{
    hr_app *app = context;
    (void)node;
    hb_reset(&app->estimator);
}

int hr_app_init(hr_app *app, const co_port *port, const hr_inputs *inputs, uint8_t node_id)
{
    if ((app == NULL) || (port == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    memset(app, 0, sizeof *app);
    if (inputs != NULL) {
        app->inputs = *inputs;
    }
    co_node_hooks hooks = {app, on_sync, on_state, on_reset_application};
    return co_node_init(&app->node, &od_hr_dictionary, port, &hooks, node_id);
}
