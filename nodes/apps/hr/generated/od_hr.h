/* generated from src/orac/protocol/nodes/hr.toml by orac.protocol.generate — do not edit */
/* ORAC heart-rate node: beat-to-beat interval and heart rate */
#ifndef ORAC_OD_HR_H
#define ORAC_OD_HR_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"
#include "co_quantise.h"

#define OD_HR_DEFAULT_NODE_ID 96u
#define OD_HR_PRODUCT_CODE 0x00000007u
#define OD_HR_REVISION 0x00010000u

#define OD_HR_STIMULUS_COLUMN_BEAT_COUNT "beat_count"
#define OD_HR_STIMULUS_COLUMN_LAST_BEAT_AGE_US "last_beat_age_us"
#define OD_HR_STIMULUS_COLUMN_COUNT 2u
extern const char *const od_hr_stimulus_columns[OD_HR_STIMULUS_COLUMN_COUNT];

/* The fields of the kind's descriptor (core/co_app.h) its dictionary defines. */
#define OD_HR_APP_FIELDS                                                                                               \
    .kind = "hr", .default_node_id = OD_HR_DEFAULT_NODE_ID, .columns = od_hr_stimulus_columns,                         \
    .count = OD_HR_STIMULUS_COLUMN_COUNT

/* [flags.hr_status] bit masks */
#define OD_HR_HR_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_HR_HR_STATUS_INTERVAL_REJECTED (1u << 1)
#define OD_HR_HR_STATUS_NEW_BEAT (1u << 2)
#define OD_HR_HR_STATUS_BEAT_TIMEOUT (1u << 3)
#define OD_HR_HR_STATUS_SATURATED (1u << 4)

/* 0x2000:3 Heart rate: 1/min per count, into its UNSIGNED16 */
#define OD_HR_SCALE_HEART_SAMPLE_HEART_RATE 0.01
static inline uint16_t od_hr_encode_heart_sample_heart_rate(double value, bool *clipped)
{
    return (uint16_t)co_quantise(value, OD_HR_SCALE_HEART_SAMPLE_HEART_RATE, 0, UINT16_MAX, clipped);
}

/* 0x2000:4 Beat interval: s per count, into its UNSIGNED16 */
#define OD_HR_SCALE_HEART_SAMPLE_BEAT_INTERVAL 0.0001
static inline uint16_t od_hr_encode_heart_sample_beat_interval(double value, bool *clipped)
{
    return (uint16_t)co_quantise(value, OD_HR_SCALE_HEART_SAMPLE_BEAT_INTERVAL, 0, UINT16_MAX, clipped);
}

/* Every non-constant dictionary value: the communication area, then the
   application and diagnostic objects in index order. Zero until
   co_node_init() restores the defaults (and stored parameters). */
/* clang-format off */
struct od_hr_ram {
    co_communication comm; /* 0x1000-0x1FFF, layout in nodes/core/co_comm.h */
    struct od_hr_heart_sample { /* 0x2000 Heart sample */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags hr_status */
        uint16_t heart_rate; /* 0x2000:3, Heart rate, UNSIGNED16, ro, x 0.01 1/min, PDO */
        uint16_t beat_interval; /* 0x2000:4, Beat interval, UNSIGNED16, ro, x 0.0001 s, PDO */
        uint16_t beats_accepted; /* 0x2000:5, Beats accepted, UNSIGNED16, ro, beats, PDO */
        uint16_t beats_rejected; /* 0x2000:6, Beats rejected, UNSIGNED16, ro, beats, PDO */
    } heart_sample;
    struct od_hr_heart_configuration { /* 0x2100 Heart configuration */
        float minimum_interval; /* 0x2100:1, Minimum interval, REAL32, rw, s, range [0.1, 2.0] */
        float maximum_interval; /* 0x2100:2, Maximum interval, REAL32, rw, s, range [0.3, 5.0] */
        float maximum_change; /* 0x2100:3, Maximum change, REAL32, rw, 1, range [0.01, 10.0] */
        float beat_timeout; /* 0x2100:4, Beat timeout, REAL32, rw, s, range [0.5, 60.0] */
        uint32_t sample_period; /* 0x2100:5, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
    } heart_configuration;
    struct od_hr_diagnostic_loopback { /* 0x5000 Diagnostic loopback */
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
struct od_hr_constants {
    char manufacturer_device_name[16]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    uint8_t heart_sample_highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t heart_configuration_highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_loopback_highest_sub_index_supported; /* 0x5000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_pattern[1024]; /* 0x5001:0, Diagnostic pattern, DOMAIN, const */
};
/* clang-format on */

struct od_hr {
    struct od_hr_ram ram;
};

/* The live values (the application reads and writes od_hr.ram.<object>.<entry>). */
extern struct od_hr od_hr;
/* The defaults, restored at start-up and by NMT reset node / reset communication. */
extern const struct od_hr_ram od_hr_defaults;
extern const struct od_hr_constants od_hr_constants;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_hr_dictionary;

#endif /* ORAC_OD_HR_H */
