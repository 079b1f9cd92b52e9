/* generated from src/orac/protocol/nodes/seat.toml by orac.protocol.generate — do not edit */
/* ORAC seat node: seat position, velocity and acceleration relative to the boat */
#ifndef ORAC_OD_SEAT_H
#define ORAC_OD_SEAT_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"
#include "co_quantise.h"

#define OD_SEAT_DEFAULT_NODE_ID 32u
#define OD_SEAT_PRODUCT_CODE 0x00000005u
#define OD_SEAT_REVISION 0x00010000u

#define OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS "encoder_counts"
#define OD_SEAT_STIMULUS_COLUMN_SYNC_LATCH_US "sync_latch_us"
#define OD_SEAT_STIMULUS_COLUMN_COUNT 2u
extern const char *const od_seat_stimulus_columns[OD_SEAT_STIMULUS_COLUMN_COUNT];

/* The fields of the kind's descriptor (core/co_app.h) its dictionary defines. */
#define OD_SEAT_APP_FIELDS                                                                                             \
    .kind = "seat", .default_node_id = OD_SEAT_DEFAULT_NODE_ID, .columns = od_seat_stimulus_columns,                   \
    .count = OD_SEAT_STIMULUS_COLUMN_COUNT

/* [flags.seat_status] bit masks */
#define OD_SEAT_SEAT_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_SEAT_SEAT_STATUS_ENCODER_JUMP (1u << 1)
#define OD_SEAT_SEAT_STATUS_SATURATED (1u << 2)
#define OD_SEAT_SEAT_STATUS_FILTER_RESET (1u << 3)

/* 0x2000:3 Position: m per count, into its INTEGER16 */
#define OD_SEAT_SCALE_SEAT_SAMPLE_POSITION 0.0001
static inline int16_t od_seat_encode_seat_sample_position(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_SEAT_SCALE_SEAT_SAMPLE_POSITION, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:4 Velocity: m/s per count, into its INTEGER16 */
#define OD_SEAT_SCALE_SEAT_SAMPLE_VELOCITY 0.0001
static inline int16_t od_seat_encode_seat_sample_velocity(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_SEAT_SCALE_SEAT_SAMPLE_VELOCITY, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:5 Acceleration: m/s^2 per count, into its INTEGER16 */
#define OD_SEAT_SCALE_SEAT_SAMPLE_ACCELERATION 0.001
static inline int16_t od_seat_encode_seat_sample_acceleration(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_SEAT_SCALE_SEAT_SAMPLE_ACCELERATION, INT16_MIN, INT16_MAX, clipped);
}

/* Every non-constant dictionary value: the communication area, then the
   application and diagnostic objects in index order. Zero until
   co_node_init() restores the defaults (and stored parameters). */
/* clang-format off */
struct od_seat_ram {
    co_communication comm; /* 0x1000-0x1FFF, layout in nodes/core/co_comm.h */
    struct od_seat_seat_sample { /* 0x2000 Seat sample */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags seat_status */
        int16_t position; /* 0x2000:3, Position, INTEGER16, ro, x 0.0001 m, PDO */
        int16_t velocity; /* 0x2000:4, Velocity, INTEGER16, ro, x 0.0001 m/s, PDO */
        int16_t acceleration; /* 0x2000:5, Acceleration, INTEGER16, ro, x 0.001 m/s^2, PDO */
        int32_t encoder_counts; /* 0x2000:6, Encoder counts, INTEGER32, ro, counts, PDO */
    } seat_sample;
    struct od_seat_seat_filter_configuration { /* 0x2100 Seat filter configuration */
        float encoder_scale; /* 0x2100:1, Encoder scale, REAL32, rw, m/count, range [1e-07, 0.1] */
        float natural_frequency; /* 0x2100:2, Natural frequency, REAL32, rw, rad/s, range [0.01, 100.0] */
        float damping_ratio; /* 0x2100:3, Damping ratio, REAL32, rw, 1, range [0.0, 10.0] */
        float process_noise_q; /* 0x2100:4, Process noise Q, REAL32, rw, m^2/s^7, range [0.0, 1000000000000.0] */
        float measurement_noise_r; /* 0x2100:5, Measurement noise R, REAL32, rw, m^2, range [1e-15, 1.0] */
        uint32_t sample_period; /* 0x2100:6, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
        uint8_t smoother_lag; /* 0x2100:7, Smoother lag, UNSIGNED8, rw, samples, range [0, 1] */
        uint8_t gain_mode; /* 0x2100:8, Gain mode, UNSIGNED8, rw, 1, range [0, 1] */
        float maximum_speed; /* 0x2100:9, Maximum speed, REAL32, rw, m/s, range [0.1, 100.0] */
    } seat_filter_configuration;
    struct od_seat_diagnostic_loopback { /* 0x5000 Diagnostic loopback */
        uint8_t unsigned8; /* 0x5000:1, Unsigned8, UNSIGNED8, rw, PDO */
        uint16_t unsigned16; /* 0x5000:2, Unsigned16, UNSIGNED16, rw, PDO */
        uint32_t unsigned32; /* 0x5000:3, Unsigned32, UNSIGNED32, rw, PDO */
        int32_t integer32; /* 0x5000:4, Integer32, INTEGER32, rw, range [-1000000, 1000000], PDO */
        uint32_t write_only; /* 0x5000:5, Write only, UNSIGNED32, wo */
        int64_t integer64; /* 0x5000:6, Integer64, INTEGER64, rw, PDO */
    } diagnostic_loopback;
    uint8_t diagnostic_buffer[128]; /* 0x5002:0, Diagnostic buffer, OCTET_STRING, rw */
};

/* The constant entries (flash): sub-index 0 of records, strings, patterns. */
struct od_seat_constants {
    char manufacturer_device_name[10]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    uint8_t seat_sample_highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t seat_filter_configuration_highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_loopback_highest_sub_index_supported; /* 0x5000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_pattern[1024]; /* 0x5001:0, Diagnostic pattern, DOMAIN, const */
};
/* clang-format on */

struct od_seat {
    struct od_seat_ram ram;
};

/* The live values (the application reads and writes od_seat.ram.<object>.<entry>). */
extern struct od_seat od_seat;
/* The defaults, restored at start-up and by NMT reset node / reset communication. */
extern const struct od_seat_ram od_seat_defaults;
extern const struct od_seat_constants od_seat_constants;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_seat_dictionary;

#endif /* ORAC_OD_SEAT_H */
