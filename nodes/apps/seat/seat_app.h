/*
 * ORAC seat node application (portable: no port, no vendor header).
 *
 * On every SYNC while OPERATIONAL it reads the encoder count through the
 * app's input hook, converts it to metres with 0x2100:1, runs the Kalman
 * differentiator (core/estimators/kalman_differentiator.h) and writes 0x2000:
 *   sub1 SYNC counter (0 if the SYNC carried no counter byte)
 *   sub2 status flags (seat.toml [flags.seat_status]):
 *        bit0 sensor_absent  no encoder reading this sample (stimulus absent,
 *                            exhausted or malformed; or the filter
 *                            configuration was refused): all values are 0 and
 *                            the filter restarts at the next reading
 *        bit1 encoder_jump   |z − predicted position| > 0x2100:9 (5 m/s) × T: a
 *                            step no seat can make in one period (seat speed
 *                            peaks near 2 m/s), i.e. a slipping wheel; the step
 *                            goes into a persistent encoder-zero offset, so
 *                            velocity and acceleration do not see it
 *        bit2 saturated      a value did not fit its int16 field and was clipped
 *        bit3 filter_reset   the filter was (re)initialised at this sample
 *   sub3 position 0.1 mm, sub4 velocity 0.1 mm/s, sub5 acceleration 1 mm/s²
 *        (scales from seat.toml), rounded to nearest, clipped to int16; with
 *        0x2100:7 smoother lag = 1 (default) these are the lag-1 smoothed
 *        estimates of the PREVIOUS SYNC's sample (10 ms late at 100 Hz). On the
 *        simulated rower at 0.1 mm/count this cuts the acceleration RMS error
 *        from 1.0 to 0.37 m/s² (velocity 6.3 → 1.8 mm/s); at 0.05 mm/count to
 *        0.22 m/s² (tests/motion/test_seat_tuning.py); quantisation is
 *        what limits it, so the hardware needs ≤ 0.05 mm/count for 0.3 m/s²
 *        with a lag under 20 ms.
 *        The reading used is (counts + 0.5) × scale (the midpoint of the count).
 *   sub6 raw encoder counts
 * The core then sends TPDO1/TPDO2 as mapped.
 * 0x2100:8 gain mode 0 = full covariance recursion, 1 = steady-state gain
 * (kalman_differentiator.h; cost in benchmarks/seat.py).
 * The filter parameters 0x2100:1..9 are applied, and the filter reset, each
 * time the node enters OPERATIONAL; SDO writes while OPERATIONAL take effect
 * at the next start.
 */
#ifndef ORAC_SEAT_APP_H
#define ORAC_SEAT_APP_H

#include "co_app.h"
#include "estimators/kalman_differentiator.h"
#include "od_seat.h"

/* What the input hooks return (core/co_app.h). */
#define SEAT_INPUT_OK CO_APP_INPUT_OK
#define SEAT_INPUT_ABSENT CO_APP_INPUT_ABSENT

typedef struct seat_inputs {
    void *context;
    /* Read the encoder count latched at this SYNC. NULL = no encoder. */
    int (*read_encoder)(void *context, int32_t *counts);
    /* The node's microsecond counter latched at this SYNC, where the encoder was sampled (called after
     * read_encoder; a board returns rx_time_us, the host its stimulus's sync_latch_us). NULL or not
     * SEAT_INPUT_OK: the sample is taken as on the nominal grid. With it the filter moves each reading
     * back by the SYNC's wait behind a frame (kd_latch_offset, kd_update_offset). */
    int (*read_latch)(void *context, co_time_us rx_time_us, uint32_t *latch_us);
} seat_inputs;

typedef struct seat_app_errors {
    uint32_t sensor_absent;        /* samples without a reading */
    uint32_t filter_configuration; /* starts whose 0x2100 settings the filter refused */
    uint32_t saturated;            /* samples with a clipped value */
    uint32_t encoder_jumps;        /* unexplained steps taken into the encoder zero */
} seat_app_errors;

typedef struct seat_app {
    co_node node;
    kd_filter filter;
    kd_latch_tracker latch; /* the SYNC grid from the latched SYNC times */
    double period_s;        /* the nominal sample period (0x2100:6) */
    seat_inputs inputs;
    double jump_threshold_m;
    double slip_offset_m;      /* sum of the encoder jumps since the start */
    kd_estimate last_estimate; /* of the last sample, for diagnostics */
    seat_app_errors err;
} seat_app;

/* The descriptor (core/co_app.h) of this kind for the host, emulator and board mains. */
extern const co_app co_app_seat;

/*
 * Initialise the CANopen node on the generated seat dictionary (sends the
 * boot-up frame) with `port` and `inputs` (both copied).
 * Fails with CO_ERR_ARGUMENT (NULL, node_id outside 1..127, port without
 * can_send). Memory: sizeof(seat_app) (968 B on Cortex-M4), no heap.
 */
int seat_app_init(seat_app *app, const co_port *port, const seat_inputs *inputs, uint8_t node_id);

#endif /* ORAC_SEAT_APP_H */
