/* generated from src/orac/protocol/nodes/boat.toml by orac.protocol.generate — do not edit */
/* ORAC boat node: surge acceleration (tilt removed) and impeller distance */
#ifndef ORAC_OD_BOAT_H
#define ORAC_OD_BOAT_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"
#include "co_quantise.h"

#define OD_BOAT_DEFAULT_NODE_ID 16u
#define OD_BOAT_PRODUCT_CODE 0x00000006u
#define OD_BOAT_REVISION 0x00010000u

#define OD_BOAT_STIMULUS_COLUMN_ACC_X "acc_x"
#define OD_BOAT_STIMULUS_COLUMN_ACC_Y "acc_y"
#define OD_BOAT_STIMULUS_COLUMN_ACC_Z "acc_z"
#define OD_BOAT_STIMULUS_COLUMN_IMPELLER_PULSES "impeller_pulses"
#define OD_BOAT_STIMULUS_COLUMN_COUNT 4u
extern const char *const od_boat_stimulus_columns[OD_BOAT_STIMULUS_COLUMN_COUNT];

/* The fields of the kind's descriptor (core/co_app.h) its dictionary defines. */
#define OD_BOAT_APP_FIELDS                                                                                             \
    .kind = "boat", .default_node_id = OD_BOAT_DEFAULT_NODE_ID, .columns = od_boat_stimulus_columns,                   \
    .count = OD_BOAT_STIMULUS_COLUMN_COUNT

/* [flags.boat_status] bit masks */
#define OD_BOAT_BOAT_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_BOAT_BOAT_STATUS_ACCEL_FAULT (1u << 1)
#define OD_BOAT_BOAT_STATUS_IMPELLER_STOPPED (1u << 2)
#define OD_BOAT_BOAT_STATUS_PULSE_MISSING (1u << 3)
#define OD_BOAT_BOAT_STATUS_SATURATED (1u << 4)
#define OD_BOAT_BOAT_STATUS_TILT_SETTLING (1u << 5)

/* 0x2000:3 Surge acceleration: m/s^2 per count, into its INTEGER16 */
#define OD_BOAT_SCALE_BOAT_SAMPLE_SURGE_ACCELERATION 0.001
static inline int16_t od_boat_encode_boat_sample_surge_acceleration(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_BOAT_SCALE_BOAT_SAMPLE_SURGE_ACCELERATION, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:4 Distance: m per count, into its INTEGER32 */
#define OD_BOAT_SCALE_BOAT_SAMPLE_DISTANCE 0.001
static inline int32_t od_boat_encode_boat_sample_distance(double value, bool *clipped)
{
    return (int32_t)co_quantise(value, OD_BOAT_SCALE_BOAT_SAMPLE_DISTANCE, INT32_MIN, INT32_MAX, clipped);
}

/* 0x2000:6 Tilt: rad per count, into its INTEGER16 */
#define OD_BOAT_SCALE_BOAT_SAMPLE_TILT 0.0001
static inline int16_t od_boat_encode_boat_sample_tilt(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_BOAT_SCALE_BOAT_SAMPLE_TILT, INT16_MIN, INT16_MAX, clipped);
}

/* Every non-constant dictionary value: the communication area, then the
   application and diagnostic objects in index order. Zero until
   co_node_init() restores the defaults (and stored parameters). */
/* clang-format off */
struct od_boat_ram {
    co_communication comm; /* 0x1000-0x1FFF, layout in nodes/core/co_comm.h */
    struct od_boat_boat_sample { /* 0x2000 Boat sample */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags boat_status */
        int16_t surge_acceleration; /* 0x2000:3, Surge acceleration, INTEGER16, ro, x 0.001 m/s^2, PDO */
        int32_t distance; /* 0x2000:4, Distance, INTEGER32, ro, x 0.001 m, PDO */
        int32_t impeller_pulses; /* 0x2000:5, Impeller pulses, INTEGER32, ro, pulses, PDO */
        int16_t tilt; /* 0x2000:6, Tilt, INTEGER16, ro, x 0.0001 rad, PDO */
        int16_t accelerometer_x; /* 0x2000:7, Accelerometer x, INTEGER16, ro, code, PDO */
        int16_t accelerometer_y; /* 0x2000:8, Accelerometer y, INTEGER16, ro, code, PDO */
        int16_t accelerometer_z; /* 0x2000:9, Accelerometer z, INTEGER16, ro, code, PDO */
    } boat_sample;
    struct od_boat_boat_configuration { /* 0x2100 Boat configuration */
        float impeller_constant; /* 0x2100:1, Impeller constant, REAL32, rw, m/pulse, range [0.0001, 10.0] */
        float accelerometer_lsb; /* 0x2100:2, Accelerometer LSB, REAL32, rw, m/s^2/code, range [1e-06, 1.0] */
        float accelerometer_offset_x; /* 0x2100:3, Accelerometer offset x, REAL32, rw, m/s^2, range [-5.0, 5.0] */
        float accelerometer_offset_y; /* 0x2100:4, Accelerometer offset y, REAL32, rw, m/s^2, range [-5.0, 5.0] */
        float accelerometer_offset_z; /* 0x2100:5, Accelerometer offset z, REAL32, rw, m/s^2, range [-5.0, 5.0] */
        float tilt_time_constant; /* 0x2100:6, Tilt time constant, REAL32, rw, s, range [0.0, 3600.0] */
        float mounting_tilt; /* 0x2100:7, Mounting tilt, REAL32, rw, rad, range [-0.5, 0.5] */
        uint32_t maximum_pulse_gap; /* 0x2100:8, Maximum pulse gap, UNSIGNED32, rw, us, range [10000, 60000000] */
        uint16_t stuck_samples; /* 0x2100:9, Stuck samples, UNSIGNED16, rw, samples, range [2, 10000] */
        uint32_t sample_period; /* 0x2100:10, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
    } boat_configuration;
    struct od_boat_diagnostic_loopback { /* 0x5000 Diagnostic loopback */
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
struct od_boat_constants {
    char manufacturer_device_name[10]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    uint8_t boat_sample_highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t boat_configuration_highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_loopback_highest_sub_index_supported; /* 0x5000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_pattern[1024]; /* 0x5001:0, Diagnostic pattern, DOMAIN, const */
};
/* clang-format on */

struct od_boat {
    struct od_boat_ram ram;
};

/* The live values (the application reads and writes od_boat.ram.<object>.<entry>). */
extern struct od_boat od_boat;
/* The defaults, restored at start-up and by NMT reset node / reset communication. */
extern const struct od_boat_ram od_boat_defaults;
extern const struct od_boat_constants od_boat_constants;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_boat_dictionary;

#endif /* ORAC_OD_BOAT_H */
