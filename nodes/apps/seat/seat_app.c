#include "seat_app.h"

#include <string.h>

#include "co_app.h"

static void configure_filter(seat_app *app)
{
    const struct od_seat_ram *ram = &od_seat.ram;
    kd_settings settings = {
        .natural_frequency_rad_per_s = (double)ram->seat_filter_configuration.natural_frequency,
        .damping_ratio = (double)ram->seat_filter_configuration.damping_ratio,
        .process_noise_density = (double)ram->seat_filter_configuration.process_noise_q,
        .measurement_noise_m2 = (double)ram->seat_filter_configuration.measurement_noise_r,
        .sample_period_s = (double)ram->seat_filter_configuration.sample_period * 1e-6,
        .steady_state_gain = (int)ram->seat_filter_configuration.gain_mode,
        .smoother_lag = (int)ram->seat_filter_configuration.smoother_lag,
    };
    if (kd_configure(&app->filter, &settings) != KD_OK) {
        app->err.filter_configuration++;
    }
    app->jump_threshold_m = (double)ram->seat_filter_configuration.maximum_speed * settings.sample_period_s;
    app->slip_offset_m = 0.0;
    app->period_s = settings.sample_period_s;
    kd_latch_reset(&app->latch);
}

static void sample_sync(void *context, uint8_t counter, co_time_us rx_time_us)
{
    seat_app *app = context;
    struct od_seat_seat_sample *sample = &od_seat.ram.seat_sample;
    uint8_t status = 0;
    int32_t counts = 0;
    int input = (app->inputs.read_encoder != NULL) ? app->inputs.read_encoder(app->inputs.context, &counts)
                                                   : SEAT_INPUT_ABSENT;
    sample->sync_counter = counter;
    if ((input != SEAT_INPUT_OK) || !app->filter.configured) {
        status |= OD_SEAT_SEAT_STATUS_SENSOR_ABSENT;
        kd_reset(&app->filter);
        kd_latch_reset(&app->latch);
        memset(&app->last_estimate, 0, sizeof app->last_estimate);
        *sample = (struct od_seat_seat_sample){.sync_counter = counter}; /* every value 0 */
        app->err.sensor_absent++;
    } else {
        bool first = !app->filter.initialised;
        /* where in the SYNC grid this sample was taken (the SYNC waits behind a frame, DESIGN.md §3) */
        uint32_t latch_us = 0;
        double offset_s = 0.0;
        if ((app->inputs.read_latch != NULL) &&
            (app->inputs.read_latch(app->inputs.context, rx_time_us, &latch_us) == SEAT_INPUT_OK)) {
            offset_s = kd_latch_offset(&app->latch, latch_us, app->period_s);
        } else {
            kd_latch_reset(&app->latch);
        }
        /* The count k means the position lies in [k, k+1) × scale: its midpoint is the
         * unbiased reading (quantisation error uniform, variance scale²/12 = R). */
        double z = ((double)counts + 0.5) * (double)od_seat.ram.seat_filter_configuration.encoder_scale;
        if (!first) {
            /* A slipping wheel loses or gains counts in a step no seat can make in one
             * period: the step is not motion. Take it into the encoder zero (the offset
             * persists) so velocity and acceleration never see it; flag the sample. */
            double unexplained = (z - app->slip_offset_m) - kd_predicted_position(&app->filter);
            if ((unexplained > app->jump_threshold_m) || (unexplained < -app->jump_threshold_m)) {
                app->slip_offset_m += unexplained;
                app->err.encoder_jumps++;
                status |= OD_SEAT_SEAT_STATUS_ENCODER_JUMP;
            }
        }
        z -= app->slip_offset_m;
        kd_estimate *estimate = &app->last_estimate;
        kd_update_offset(&app->filter, z, offset_s, estimate);
        if (first) {
            status |= OD_SEAT_SEAT_STATUS_FILTER_RESET;
        }
        bool saturated = false;
        /* with the lag-1 smoother the sample carries the estimate of the previous SYNC (0x2100:7) */
        sample->position = od_seat_encode_seat_sample_position(estimate->lagged_position_m, &saturated);
        sample->velocity = od_seat_encode_seat_sample_velocity(estimate->lagged_velocity_m_per_s, &saturated);
        sample->acceleration = od_seat_encode_seat_sample_acceleration(estimate->lagged_acceleration_m_per_s2,
                                                                       &saturated);
        sample->encoder_counts = counts;
        if (saturated) {
            status |= OD_SEAT_SEAT_STATUS_SATURATED;
            app->err.saturated++;
        }
    }
    sample->status = status;
}

static void configure(void *app)
{
    configure_filter(app); /* also resets: the first sample carries filter_reset */
}

static void reset(void *context)
{
    seat_app *app = context;
    kd_reset(&app->filter);
    kd_latch_reset(&app->latch);
}

static const co_app_class seat_class = CO_APP_CLASS(seat_app, od_seat_dictionary, sample_sync, configure, reset);

int seat_app_init(seat_app *app, const co_port *port, const seat_inputs *inputs, uint8_t node_id)
{
    return co_app_node_init(&seat_class, app, port, inputs, node_id);
}
