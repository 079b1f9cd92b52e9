#include "boat_app.h"

#include "co_app.h"

static void configure(void *context)
{
    boat_app *app = context;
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

static int16_t clip_code(int32_t code)
{
    return (int16_t)((code > INT16_MAX) ? INT16_MAX : ((code < INT16_MIN) ? INT16_MIN : code));
}

static void sample_sync(void *context, uint8_t counter, co_time_us rx_time_us)
{
    boat_app *app = context;
    (void)rx_time_us;
    struct od_boat_boat_sample *sample = &od_boat.ram.boat_sample;
    int32_t codes[3] = {0, 0, 0};
    int32_t pulses = 0;
    int input = (app->inputs.read != NULL) ? app->inputs.read(app->inputs.context, codes, &pulses) : BOAT_INPUT_ABSENT;
    uint8_t status = 0;
    sample->sync_counter = counter;
    if ((input != BOAT_INPUT_OK) || !app->conditioning.configured) {
        status |= OD_BOAT_BOAT_STATUS_SENSOR_ABSENT;
        bc_reset(&app->conditioning);
        *sample = (struct od_boat_boat_sample){.sync_counter = counter}; /* every value 0 */
        app->err.sensor_absent++;
    } else {
        bc_output out;
        bc_update(&app->conditioning, codes, pulses, &out);
        bool saturated = false;
        sample->surge_acceleration = od_boat_encode_boat_sample_surge_acceleration(out.surge_acceleration_m_per_s2,
                                                                                   &saturated);
        sample->distance = od_boat_encode_boat_sample_distance(out.distance_m, &saturated);
        sample->tilt = od_boat_encode_boat_sample_tilt(out.tilt_rad, &saturated);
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

static void reset(void *context)
{
    boat_app *app = context;
    bc_reset(&app->conditioning);
}

static const co_app_class boat_class = CO_APP_CLASS(boat_app, od_boat_dictionary, sample_sync, configure, reset);

int boat_app_init(boat_app *app, const co_port *port, const boat_inputs *inputs, uint8_t node_id)
{
    return co_app_node_init(&boat_class, app, port, inputs, node_id);
}
