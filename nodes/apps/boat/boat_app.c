#include "boat_app.h"

#include <string.h>

static void configure(boat_app *app)
{
    const struct od_boat_boat_configuration *c = &od_boat.ram.boat_configuration;
    bc_settings settings = {
        .impeller_m_per_pulse = (double)c->impeller_constant,
        .accelerometer_lsb_m_per_s2 = (double)c->accelerometer_lsb,
        .accelerometer_offset_m_per_s2 = {(double)c->accelerometer_offset_x, (double)c->accelerometer_offset_y,
                                          (double)c->accelerometer_offset_z},
        .tilt_time_constant_s = (double)c->tilt_time_constant,
        .mounting_tilt_rad = (double)c->mounting_tilt,
        .maximum_gap_s = (double)c->maximum_pulse_gap * 1e-6,
        .stuck_samples = c->stuck_samples,
        .sample_period_s = (double)c->sample_period * 1e-6,
    };
    if (bc_configure(&app->conditioning, &settings) != BC_OK) {
        app->err.configuration++;
    }
}

static int16_t to_int16(double value, double scale, bool *saturated)
{
    double counts = value / scale;
    if (counts != counts) {
        *saturated = true;
        return 0;
    }
    if (counts >= 32767.0) {
        *saturated = *saturated || (counts > 32767.0);
        return INT16_MAX;
    }
    if (counts <= -32768.0) {
        *saturated = *saturated || (counts < -32768.0);
        return INT16_MIN;
    }
    return (int16_t)((counts >= 0.0) ? (counts + 0.5) : (counts - 0.5));
}

static int32_t to_int32(double value, double scale, bool *saturated)
{
    double counts = value / scale;
    if (counts != counts) {
        *saturated = true;
        return 0;
    }
    if (counts >= 2147483647.0) {
        *saturated = true;
        return INT32_MAX;
    }
    if (counts <= -2147483648.0) {
        *saturated = true;
        return INT32_MIN;
    }
    return (int32_t)((counts >= 0.0) ? (counts + 0.5) : (counts - 0.5));
}

static int16_t clip_code(int32_t code)
{
    return (int16_t)((code > INT16_MAX) ? INT16_MAX : ((code < INT16_MIN) ? INT16_MIN : code));
}

static void on_sync(void *context, co_node *node, uint8_t counter, co_time_us rx_time_us)
{
    boat_app *app = context;
    (void)node;
    (void)rx_time_us;
    struct od_boat_boat_sample *sample = &od_boat.ram.boat_sample;
    int32_t codes[3] = {0, 0, 0};
    int32_t pulses = 0;
    int input = (app->inputs.read != NULL) ? app->inputs.read(app->inputs.context, codes, &pulses)
                                           : BOAT_INPUT_ABSENT;
    uint8_t status = 0;
    sample->sync_counter = counter;
    if ((input != BOAT_INPUT_OK) || !app->conditioning.configured) {
        status |= OD_BOAT_BOAT_STATUS_SENSOR_ABSENT;
        bc_reset(&app->conditioning);
        sample->surge_acceleration = 0;
        sample->distance = 0;
        sample->impeller_pulses = 0;
        sample->tilt = 0;
        sample->accelerometer_x = 0;
        sample->accelerometer_y = 0;
        sample->accelerometer_z = 0;
        app->err.sensor_absent++;
    } else {
        bc_output out;
        bc_update(&app->conditioning, codes, pulses, &out);
        bool saturated = false;
        sample->surge_acceleration =
            to_int16(out.surge_acceleration_m_per_s2, OD_BOAT_SCALE_BOAT_SAMPLE_SURGE_ACCELERATION, &saturated);
        sample->distance = to_int32(out.distance_m, OD_BOAT_SCALE_BOAT_SAMPLE_DISTANCE, &saturated);
        sample->tilt = to_int16(out.tilt_rad, OD_BOAT_SCALE_BOAT_SAMPLE_TILT, &saturated);
        sample->impeller_pulses = pulses;
        sample->accelerometer_x = clip_code(codes[0]);
        sample->accelerometer_y = clip_code(codes[1]);
        sample->accelerometer_z = clip_code(codes[2]);
        if ((out.flags & BC_ACCEL_FAULT) != 0u) {
            status |= OD_BOAT_BOAT_STATUS_ACCEL_FAULT;
            app->err.accel_fault++;
        }
        if ((out.flags & BC_IMPELLER_STOPPED) != 0u) {
            status |= OD_BOAT_BOAT_STATUS_IMPELLER_STOPPED;
            app->err.impeller_stopped++;
        }
        if ((out.flags & BC_PULSE_MISSING) != 0u) {
            status |= OD_BOAT_BOAT_STATUS_PULSE_MISSING;
            app->err.pulse_missing++;
        }
        if ((out.flags & BC_TILT_SETTLING) != 0u) {
            status |= OD_BOAT_BOAT_STATUS_TILT_SETTLING;
        }
        if (saturated) {
            status |= OD_BOAT_BOAT_STATUS_SATURATED;
            app->err.saturated++;
        }
    }
    sample->status = status;
}

static void on_state(void *context, co_node *node, co_nmt_state previous, co_nmt_state current)
{
    boat_app *app = context;
    (void)node;
    (void)previous;
    if (current == CO_NMT_OPERATIONAL) {
        configure(app);
    }
}

static void on_reset_application(void *context, co_node *node)
{
    boat_app *app = context;
    (void)node;
    bc_reset(&app->conditioning);
}

int boat_app_init(boat_app *app, const co_port *port, const boat_inputs *inputs, uint8_t node_id)
{
    if ((app == NULL) || (port == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    memset(app, 0, sizeof *app);
    if (inputs != NULL) {
        app->inputs = *inputs;
    }
    co_node_hooks hooks = {app, on_sync, on_state, on_reset_application};
    return co_node_init(&app->node, &od_boat_dictionary, port, &hooks, node_id);
}
