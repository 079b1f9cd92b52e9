#include "stretcher_app.h"

#include <math.h>
#include <string.h>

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

static void condition(stretcher_app *app, enum stretcher_condition which, bool active, uint32_t info)
{
    if (active && !app->condition_active[which]) {
        (void)co_node_emcy_raise(&app->node, (uint8_t)(CO_EMCY_APPLICATION + (unsigned)which),
                                 (uint16_t)(STRETCHER_EMCY_CODE_BASE + (unsigned)which), info);
    } else if (!active && app->condition_active[which]) {
        (void)co_node_emcy_clear(&app->node, (uint8_t)(CO_EMCY_APPLICATION + (unsigned)which));
    }
    app->condition_active[which] = active;
}

static int16_t to_int16(double value, double scale, bool *clipped)
{
    double counts = value / scale;
    if (!isfinite(counts)) {
        *clipped = true;
        return 0;
    }
    if (counts >= 32767.0) {
        *clipped = *clipped || (counts > 32767.0);
        return INT16_MAX;
    }
    if (counts <= -32768.0) {
        *clipped = *clipped || (counts < -32768.0);
        return INT16_MIN;
    }
    return (int16_t)((counts >= 0.0) ? (counts + 0.5) : (counts - 0.5));
}

static void configure(stretcher_app *app)
{
    stretcher_settings settings;
    stretcher_app_settings(&settings);
    int result = stretcher_channel_configure(&app->channel, &settings);
    uint32_t refused = (app->channel.push.ready ? 0u : 1u) | (app->channel.pull.ready ? 0u : 2u);
    if (result != STRETCHER_OK) {
        app->err.configuration++;
    } else if (refused != 0u) {
        app->err.set_refused++;
    }
    condition(app, STRETCHER_CONDITION_NOT_CALIBRATED, result != STRETCHER_OK, refused);
}

static void on_sync(void *context, co_node *node, uint8_t counter, co_time_us rx_time_us)
{
    stretcher_app *app = context;
    (void)node;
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
    sample->normal_force = to_int16(e->normal_force, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_NORMAL_FORCE, &clipped);
    sample->shear_force = to_int16(e->shear_force, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_SHEAR_FORCE, &clipped);
    sample->centre_of_force_x = to_int16(e->x, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_X, &clipped);
    sample->centre_of_force_y = to_int16(e->y, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_Y, &clipped);
    double residual = e->residual_rms_v / OD_STRETCHER_SCALE_STRETCHER_SAMPLE_FIT_RESIDUAL;
    sample->fit_residual = (residual >= 65535.0) ? UINT16_MAX : (uint16_t)(residual + 0.5);
    uint8_t status = out->status;
    if (clipped) {
        app->err.clipped++;
        status |= STRETCHER_OUT_OF_RANGE; /* a value that does not fit its field is not passed on as valid */
    }
    sample->status = status;
    app->err.sensor_absent += ((status & STRETCHER_SENSOR_ABSENT) != 0u) ? 1u : 0u;
    app->err.saturated += ((status & STRETCHER_SATURATED) != 0u) ? 1u : 0u;
    app->err.out_of_range += ((status & STRETCHER_OUT_OF_RANGE) != 0u) ? 1u : 0u;
    condition(app, STRETCHER_CONDITION_SATURATED, (status & STRETCHER_SATURATED) != 0u, 0u);
    condition(app, STRETCHER_CONDITION_OUT_OF_RANGE, (status & STRETCHER_OUT_OF_RANGE) != 0u, 0u);
}

static void on_state(void *context, co_node *node, co_nmt_state previous, co_nmt_state current)
{
    stretcher_app *app = context;
    (void)node;
    (void)previous;
    if (current == CO_NMT_OPERATIONAL) {
        configure(app);
    }
}

static void on_reset_application(void *context, co_node *node)
{
    stretcher_app *app = context;
    (void)node;
    memset(&app->channel, 0, sizeof app->channel);
}

int stretcher_app_init(stretcher_app *app, const co_port *port, const stretcher_inputs *inputs, uint8_t node_id)
{
    if ((app == NULL) || (port == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    memset(app, 0, sizeof *app);
    if (inputs != NULL) {
        app->inputs = *inputs;
    }
    co_node_hooks hooks = {app, on_sync, on_state, on_reset_application};
    return co_node_init(&app->node, &od_stretcher_dictionary, port, &hooks, node_id);
}
