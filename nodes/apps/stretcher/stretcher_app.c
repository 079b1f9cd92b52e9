#include "stretcher_app.h"

#include <string.h>

#include "co_app.h"

_Static_assert(sizeof(struct od_stretcher_stretcher_push_coefficients) == SL_CHANNELS * SL_UNKNOWNS * sizeof(float),
               "push coefficients: 24 floats, ch1 Cf Cx Cy Cs, ch2 ...");
_Static_assert(sizeof(struct od_stretcher_stretcher_pull_coefficients) == SL_CHANNELS * SL_UNKNOWNS * sizeof(float),
               "pull coefficients: 24 floats");

static void copy_set(sl_coefficients *to, const void *from)
{
    float values[SL_CHANNELS * SL_UNKNOWNS];
    memcpy(values, from, sizeof values);
    for (int j = 0; j < SL_CHANNELS; j++) {
        for (int k = 0; k < SL_UNKNOWNS; k++) {
            to->c[j][k] = (double)values[j * SL_UNKNOWNS + k];
        }
    }
}

void stretcher_app_settings(stretcher_settings *settings)
{
    const struct od_stretcher_ram *ram = &od_stretcher.ram;
    const struct od_stretcher_stretcher_configuration *cfg = &ram->stretcher_configuration;
    memset(settings, 0, sizeof *settings);
    copy_set(&settings->push, &ram->stretcher_push_coefficients);
    copy_set(&settings->pull, &ram->stretcher_pull_coefficients);
    const float offsets[SL_CHANNELS] = {cfg->offset_ch1, cfg->offset_ch2, cfg->offset_ch3,
                                        cfg->offset_ch4, cfg->offset_ch5, cfg->offset_ch6};
    for (int j = 0; j < SL_CHANNELS; j++) {
        settings->offsets_v[j] = (double)offsets[j];
    }
    settings->lsb_v = (double)cfg->channel_lsb;
    settings->sample_period_s = (double)cfg->sample_period * 1e-6;
    settings->cutoff_hz = (double)cfg->anti_alias_cutoff;
    settings->cof_threshold_n = (double)cfg->cof_force_threshold;
    settings->force_range_n = (double)cfg->normal_force_range;
}

static void configure(void *context)
{
    stretcher_app *app = context;
    stretcher_settings settings;
    stretcher_app_settings(&settings);
    int result = stretcher_channel_configure(&app->channel, &settings);
    uint32_t refused = (app->channel.push.ready ? 0u : 1u) | (app->channel.pull.ready ? 0u : 2u);
    if (result != STRETCHER_OK) {
        app->err.configuration++;
    } else if (refused != 0u) {
        app->err.set_refused++;
    }
    co_app_condition(&app->node, STRETCHER_CONDITION_NOT_CALIBRATED, result != STRETCHER_OK, refused);
}

static void sample_sync(void *context, uint8_t counter, co_time_us rx_time_us)
{
    stretcher_app *app = context;
    (void)rx_time_us;
    struct od_stretcher_stretcher_sample *sample = &od_stretcher.ram.stretcher_sample;
    int32_t codes[SL_CHANNELS] = {0};
    bool present = (app->inputs.read_channels != NULL) &&
                   (app->inputs.read_channels(app->inputs.context, codes) == STRETCHER_INPUT_OK);
    stretcher_output *out = &app->last;
    stretcher_channel_sample(&app->channel, present ? codes : NULL, out);

    bool clipped = false;
    const sl_estimate *e = &out->estimate;
    sample->sync_counter = counter;
    sample->normal_force = od_stretcher_encode_stretcher_sample_normal_force(e->normal_force, &clipped);
    sample->shear_force = od_stretcher_encode_stretcher_sample_shear_force(e->shear_force, &clipped);
    sample->centre_of_force_x = od_stretcher_encode_stretcher_sample_centre_of_force_x(e->x, &clipped);
    sample->centre_of_force_y = od_stretcher_encode_stretcher_sample_centre_of_force_y(e->y, &clipped);
    bool residual_clipped = false; /* the residual is a quality figure: clipping it does not flag the sample */
    sample->fit_residual = od_stretcher_encode_stretcher_sample_fit_residual(e->residual_rms_v, &residual_clipped);
    uint8_t status = out->status;
    if (clipped) {
        app->err.clipped++;
        status |= STRETCHER_OUT_OF_RANGE; /* a value that does not fit its field is not passed on as valid */
    }
    sample->status = status;
    app->err.sensor_absent += ((status & STRETCHER_SENSOR_ABSENT) != 0u) ? 1u : 0u;
    app->err.saturated += ((status & STRETCHER_SATURATED) != 0u) ? 1u : 0u;
    app->err.out_of_range += ((status & STRETCHER_OUT_OF_RANGE) != 0u) ? 1u : 0u;
    co_app_condition(&app->node, STRETCHER_CONDITION_SATURATED, (status & STRETCHER_SATURATED) != 0u, 0u);
    co_app_condition(&app->node, STRETCHER_CONDITION_OUT_OF_RANGE, (status & STRETCHER_OUT_OF_RANGE) != 0u, 0u);
}

static void reset(void *context)
{
    stretcher_app *app = context;
    memset(&app->channel, 0, sizeof app->channel);
}

static const co_app_class stretcher_class = CO_APP_CLASS_EMCY(stretcher_app, od_stretcher_dictionary, sample_sync,
                                                              configure, reset, STRETCHER_EMCY_CODE_BASE);

int stretcher_app_init(stretcher_app *app, const co_port *port, const stretcher_inputs *inputs, uint8_t node_id)
{
    return co_app_node_init(&stretcher_class, app, port, inputs, node_id);
}
