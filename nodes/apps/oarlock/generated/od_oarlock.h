/* generated from src/orac/protocol/nodes/oarlock.toml by orac.protocol.generate — do not edit */
/* ORAC oarlock force node: pin force normal to the oar, optional sweep angle */
#ifndef ORAC_OD_OARLOCK_H
#define ORAC_OD_OARLOCK_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"
#include "co_quantise.h"

#define OD_OARLOCK_DEFAULT_NODE_ID 48u
#define OD_OARLOCK_PRODUCT_CODE 0x00000006u
#define OD_OARLOCK_REVISION 0x00010000u

#define OD_OARLOCK_STIMULUS_COLUMN_BRIDGE_CODE "bridge_code"
#define OD_OARLOCK_STIMULUS_COLUMN_SWEEP_CODE "sweep_code"
#define OD_OARLOCK_STIMULUS_COLUMN_COUNT 2u
extern const char *const od_oarlock_stimulus_columns[OD_OARLOCK_STIMULUS_COLUMN_COUNT];

/* The fields of the kind's descriptor (core/co_app.h) its dictionary defines. */
#define OD_OARLOCK_APP_FIELDS                                                                                          \
    .kind = "oarlock", .default_node_id = OD_OARLOCK_DEFAULT_NODE_ID, .columns = od_oarlock_stimulus_columns,          \
    .count = OD_OARLOCK_STIMULUS_COLUMN_COUNT

/* [flags.oarlock_status] bit masks */
#define OD_OARLOCK_OARLOCK_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_OARLOCK_OARLOCK_STATUS_SATURATED (1u << 1)
#define OD_OARLOCK_OARLOCK_STATUS_OUT_OF_RANGE (1u << 2)
#define OD_OARLOCK_OARLOCK_STATUS_EXTRAPOLATED (1u << 3)
#define OD_OARLOCK_OARLOCK_STATUS_TARING (1u << 4)
#define OD_OARLOCK_OARLOCK_STATUS_TARE_REFUSED (1u << 5)
#define OD_OARLOCK_OARLOCK_STATUS_SWEEP_ABSENT (1u << 6)
#define OD_OARLOCK_OARLOCK_STATUS_NOT_CALIBRATED (1u << 7)

/* 0x2000:3 Pin force: N per count, into its INTEGER16 */
#define OD_OARLOCK_SCALE_OARLOCK_SAMPLE_PIN_FORCE 0.1
static inline int16_t od_oarlock_encode_oarlock_sample_pin_force(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_OARLOCK_SCALE_OARLOCK_SAMPLE_PIN_FORCE, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:4 Sweep angle: deg per count, into its INTEGER16 */
#define OD_OARLOCK_SCALE_OARLOCK_SAMPLE_SWEEP_ANGLE 0.01
static inline int16_t od_oarlock_encode_oarlock_sample_sweep_angle(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_OARLOCK_SCALE_OARLOCK_SAMPLE_SWEEP_ANGLE, INT16_MIN, INT16_MAX, clipped);
}

/* Every non-constant dictionary value: the communication area, then the
   application and diagnostic objects in index order. Zero until
   co_node_init() restores the defaults (and stored parameters). */
/* clang-format off */
struct od_oarlock_ram {
    co_communication comm; /* 0x1000-0x1FFF, layout in nodes/core/co_comm.h */
    struct od_oarlock_oarlock_sample { /* 0x2000 Oarlock sample */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags oarlock_status */
        int16_t pin_force; /* 0x2000:3, Pin force, INTEGER16, ro, x 0.1 N, PDO */
        int16_t sweep_angle; /* 0x2000:4, Sweep angle, INTEGER16, ro, x 0.01 deg, PDO */
        int32_t bridge_code; /* 0x2000:5, Bridge code, INTEGER32, ro, code, PDO */
        uint8_t tare_status; /* 0x2000:6, Tare status, UNSIGNED8, ro, state, PDO */
    } oarlock_sample;
    struct od_oarlock_oarlock_calibration { /* 0x2100 Oarlock calibration */
        float c0; /* 0x2100:1, C0, REAL32, rw, V, range [-2.5, 2.5] */
        float c1; /* 0x2100:2, C1, REAL32, rw, V/N, range [1e-09, 1.0] */
        float c2; /* 0x2100:3, C2, REAL32, rw, V/N^2, range [-0.001, 0.001] */
        float calibrated_force_max; /* 0x2100:4, Calibrated force max, REAL32, rw, N, range [1.0, 10000.0] */
        float bridge_lsb; /* 0x2100:5, Bridge LSB, REAL32, rw, V/code, range [1e-12, 1.0] */
    } oarlock_calibration;
    struct od_oarlock_oarlock_configuration { /* 0x2101 Oarlock configuration */
        uint32_t sample_period; /* 0x2101:1, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
        uint8_t adc_samples_per_sync; /* 0x2101:2, ADC samples per SYNC, UNSIGNED8, rw, 1, range [1, 32] */
        float anti_alias_cutoff; /* 0x2101:3, Anti-alias cutoff, REAL32, rw, Hz, range [0.0, 100000.0] */
        float force_range_min; /* 0x2101:4, Force range min, REAL32, rw, N, range [-10000.0, 0.0] */
        float force_range_max; /* 0x2101:5, Force range max, REAL32, rw, N, range [1.0, 10000.0] */
        uint8_t sweep_enabled; /* 0x2101:6, Sweep enabled, UNSIGNED8, rw, 1, range [0, 1] */
        float sweep_lsb; /* 0x2101:7, Sweep LSB, REAL32, rw, deg/code, range [1e-09, 10.0] */
        float sweep_zero_code; /* 0x2101:8, Sweep zero code, REAL32, rw, code, range [0.0, 65535.0] */
        float sweep_offset; /* 0x2101:9, Sweep offset, REAL32, rw, deg, range [-90.0, 90.0] */
    } oarlock_configuration;
    struct od_oarlock_oarlock_tare { /* 0x2102 Oarlock tare */
        uint8_t tare_command; /* 0x2102:1, Tare command, UNSIGNED8, rw, 1, range [0, 1], PDO */
        uint16_t tare_window; /* 0x2102:2, Tare window, UNSIGNED16, rw, samples, range [1, 60000] */
        float tare_max_offset; /* 0x2102:3, Tare max offset, REAL32, rw, N, range [0.1, 2500.0] */
        float tare_max_variation; /* 0x2102:4, Tare max variation, REAL32, rw, N, range [0.1, 2500.0] */
        float tare_offset_change; /* 0x2102:5, Tare offset change, REAL32, ro, V */
    } oarlock_tare;
    struct od_oarlock_diagnostic_loopback { /* 0x5000 Diagnostic loopback */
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
struct od_oarlock_constants {
    char manufacturer_device_name[13]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    uint8_t oarlock_sample_highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t oarlock_calibration_highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t oarlock_configuration_highest_sub_index_supported; /* 0x2101:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t oarlock_tare_highest_sub_index_supported; /* 0x2102:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_loopback_highest_sub_index_supported; /* 0x5000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_pattern[1024]; /* 0x5001:0, Diagnostic pattern, DOMAIN, const */
};
/* clang-format on */

struct od_oarlock {
    struct od_oarlock_ram ram;
};

/* The live values (the application reads and writes od_oarlock.ram.<object>.<entry>). */
extern struct od_oarlock od_oarlock;
/* The defaults, restored at start-up and by NMT reset node / reset communication. */
extern const struct od_oarlock_ram od_oarlock_defaults;
extern const struct od_oarlock_constants od_oarlock_constants;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_oarlock_dictionary;

#endif /* ORAC_OD_OARLOCK_H */
