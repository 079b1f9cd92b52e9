#include "oarlock_app.h"

#include <string.h>

#include "co_app.h"

void oarlock_app_settings(oarlock_settings *settings)
{
    const struct od_oarlock_ram *ram = &od_oarlock.ram;
    const struct od_oarlock_oarlock_calibration *cal = &ram->oarlock_calibration;
    const struct od_oarlock_oarlock_configuration *cfg = &ram->oarlock_configuration;
    const struct od_oarlock_oarlock_tare *tare = &ram->oarlock_tare;
    memset(settings, 0, sizeof *settings);
    settings->calibration.c0_v = (double)cal->c0;
    settings->calibration.c1_v_per_n = (double)cal->c1;
    settings->calibration.c2_v_per_n2 = (double)cal->c2;
    settings->calibration.calibrated_max_n = (double)cal->calibrated_force_max;
    settings->bridge_lsb_v = (double)cal->bridge_lsb;
    settings->sample_period_s = (double)cfg->sample_period * 1e-6;
    settings->adc_samples_per_sync = cfg->adc_samples_per_sync;
    settings->cutoff_hz = (double)cfg->anti_alias_cutoff;
    settings->force_min_n = (double)cfg->force_range_min;
    settings->force_max_n = (double)cfg->force_range_max;
    settings->sweep_enabled = cfg->sweep_enabled != 0u;
    settings->sweep_lsb_deg = (double)cfg->sweep_lsb;
    settings->sweep_zero_code = (double)cfg->sweep_zero_code;
    settings->sweep_offset_deg = (double)cfg->sweep_offset;
    settings->tare_window_samples = tare->tare_window;
    settings->tare_max_offset_n = (double)tare->tare_max_offset;
    settings->tare_max_variation_n = (double)tare->tare_max_variation;
}

static void configure(void *context)
{
    oarlock_app *app = context;
    oarlock_settings settings;
    oarlock_app_settings(&settings);
    bool refused = oarlock_channel_configure(&app->channel, &settings) != OARLOCK_OK;
    if (refused) {
        app->err.configuration++;
    }
    co_app_condition(&app->node, OARLOCK_CONDITION_NOT_CALIBRATED, refused, 0u);
}

static void sample_sync(void *context, uint8_t counter, co_time_us rx_time_us)
{
    oarlock_app *app = context;
    (void)rx_time_us; /* the sample instant; the host stimulus is indexed by SYNC, not time */
    struct od_oarlock_oarlock_sample *sample = &od_oarlock.ram.oarlock_sample;
    struct od_oarlock_oarlock_tare *tare = &od_oarlock.ram.oarlock_tare;

    if (tare->tare_command != 0u) {
        tare->tare_command = 0u; /* taken: reads back 0 */
        /* the window and thresholds are read now, so they may be written just before the command */
        oarlock_settings now;
        oarlock_app_settings(&now);
        app->channel.settings.tare_window_samples = now.tare_window_samples;
        app->channel.settings.tare_max_offset_n = now.tare_max_offset_n;
        app->channel.settings.tare_max_variation_n = now.tare_max_variation_n;
        (void)oarlock_channel_tare(&app->channel);
    }

    int32_t codes[OARLOCK_ADC_SAMPLES_MAX];
    uint32_t count = 0;
    oarlock_input input = {codes, 0u, false, 0};
    if ((app->inputs.read_bridge != NULL) &&
        (app->inputs.read_bridge(app->inputs.context, codes, OARLOCK_ADC_SAMPLES_MAX, &count) == OARLOCK_INPUT_OK)) {
        input.bridge_count = (count > OARLOCK_ADC_SAMPLES_MAX) ? OARLOCK_ADC_SAMPLES_MAX : count;
    }
    if (app->inputs.read_sweep != NULL) {
        input.sweep_present = app->inputs.read_sweep(app->inputs.context, &input.sweep_code) == OARLOCK_INPUT_OK;
    }
    int tare_before = app->channel.tare.state;
    oarlock_output *out = &app->last;
    oarlock_channel_sample(&app->channel, &input, out);

    if ((tare_before == QF_TARE_RUNNING) && (out->tare_state == QF_TARE_DONE)) {
        od_oarlock.ram.oarlock_calibration.c0 = (float)app->channel.settings.calibration.c0_v;
        tare->tare_offset_change = (float)app->channel.tare.last_change_v;
        app->err.tare_done++;
        co_app_condition(&app->node, OARLOCK_CONDITION_TARE_REFUSED, false, 0u);
    }
    if ((out->status & OARLOCK_TARE_REFUSED) != 0u) {
        app->err.tare_refused++;
        co_app_condition(&app->node, OARLOCK_CONDITION_TARE_REFUSED, true, out->tare_state);
    }
    app->err.sensor_absent += ((out->status & OARLOCK_SENSOR_ABSENT) != 0u) ? 1u : 0u;
    app->err.saturated += ((out->status & OARLOCK_SATURATED) != 0u) ? 1u : 0u;
    app->err.out_of_range += ((out->status & OARLOCK_OUT_OF_RANGE) != 0u) ? 1u : 0u;
    co_app_condition(&app->node, OARLOCK_CONDITION_SATURATED, (out->status & OARLOCK_SATURATED) != 0u,
                     (uint32_t)out->bridge_code);
    co_app_condition(&app->node, OARLOCK_CONDITION_OUT_OF_RANGE, (out->status & OARLOCK_OUT_OF_RANGE) != 0u,
                     (uint32_t)out->bridge_code);

    bool clipped = false;
    sample->sync_counter = counter;
    sample->pin_force = od_oarlock_encode_oarlock_sample_pin_force(out->pin_force_n, &clipped);
    sample->sweep_angle = od_oarlock_encode_oarlock_sample_sweep_angle(out->sweep_deg, &clipped);
    sample->bridge_code = out->bridge_code;
    sample->tare_status = out->tare_state;
    sample->status = out->status;
    if (clipped) {
        app->err.clipped++;
    }
}

static void reset(void *context)
{
    oarlock_app *app = context;
    memset(&app->channel, 0, sizeof app->channel);
}

static const co_app_class oarlock_class = CO_APP_CLASS_EMCY(oarlock_app, od_oarlock_dictionary, sample_sync, configure,
                                                            reset, OARLOCK_EMCY_CODE_BASE);

int oarlock_app_init(oarlock_app *app, const co_port *port, const oarlock_inputs *inputs, uint8_t node_id)
{
    return co_app_node_init(&oarlock_class, app, port, inputs, node_id);
}
