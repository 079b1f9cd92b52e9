/* generated from src/orac/protocol/nodes/stretcher.toml by orac.protocol.generate — do not edit */
/* ORAC stretcher force node: foot-plate normal force, centre of force and shear */
#ifndef ORAC_OD_STRETCHER_H
#define ORAC_OD_STRETCHER_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"
#include "co_quantise.h"

#define OD_STRETCHER_DEFAULT_NODE_ID 80u
#define OD_STRETCHER_PRODUCT_CODE 0x00000007u
#define OD_STRETCHER_REVISION 0x00010000u

#define OD_STRETCHER_STIMULUS_COLUMN_CH1 "ch1"
#define OD_STRETCHER_STIMULUS_COLUMN_CH2 "ch2"
#define OD_STRETCHER_STIMULUS_COLUMN_CH3 "ch3"
#define OD_STRETCHER_STIMULUS_COLUMN_CH4 "ch4"
#define OD_STRETCHER_STIMULUS_COLUMN_CH5 "ch5"
#define OD_STRETCHER_STIMULUS_COLUMN_CH6 "ch6"
#define OD_STRETCHER_STIMULUS_COLUMN_COUNT 6u
extern const char *const od_stretcher_stimulus_columns[OD_STRETCHER_STIMULUS_COLUMN_COUNT];

/* The fields of the kind's descriptor (core/co_app.h) its dictionary defines. */
#define OD_STRETCHER_APP_FIELDS                                                                                        \
    .kind = "stretcher", .default_node_id = OD_STRETCHER_DEFAULT_NODE_ID, .columns = od_stretcher_stimulus_columns,    \
    .count = OD_STRETCHER_STIMULUS_COLUMN_COUNT

/* [flags.stretcher_status] bit masks */
#define OD_STRETCHER_STRETCHER_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_STRETCHER_STRETCHER_STATUS_SATURATED (1u << 1)
#define OD_STRETCHER_STRETCHER_STATUS_COF_UNDEFINED (1u << 2)
#define OD_STRETCHER_STRETCHER_STATUS_PULL (1u << 3)
#define OD_STRETCHER_STRETCHER_STATUS_OUT_OF_RANGE (1u << 4)
#define OD_STRETCHER_STRETCHER_STATUS_NOT_CALIBRATED (1u << 5)
#define OD_STRETCHER_STRETCHER_STATUS_POOR_FIT (1u << 6)

/* 0x2000:3 Normal force: N per count, into its INTEGER16 */
#define OD_STRETCHER_SCALE_STRETCHER_SAMPLE_NORMAL_FORCE 0.1
static inline int16_t od_stretcher_encode_stretcher_sample_normal_force(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_NORMAL_FORCE, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:4 Shear force: N per count, into its INTEGER16 */
#define OD_STRETCHER_SCALE_STRETCHER_SAMPLE_SHEAR_FORCE 0.1
static inline int16_t od_stretcher_encode_stretcher_sample_shear_force(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_SHEAR_FORCE, INT16_MIN, INT16_MAX, clipped);
}

/* 0x2000:5 Centre of force x: m per count, into its INTEGER16 */
#define OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_X 1e-05
static inline int16_t od_stretcher_encode_stretcher_sample_centre_of_force_x(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_X, INT16_MIN, INT16_MAX,
                                clipped);
}

/* 0x2000:6 Centre of force y: m per count, into its INTEGER16 */
#define OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_Y 1e-05
static inline int16_t od_stretcher_encode_stretcher_sample_centre_of_force_y(double value, bool *clipped)
{
    return (int16_t)co_quantise(value, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_CENTRE_OF_FORCE_Y, INT16_MIN, INT16_MAX,
                                clipped);
}

/* 0x2000:7 Fit residual: V per count, into its UNSIGNED16 */
#define OD_STRETCHER_SCALE_STRETCHER_SAMPLE_FIT_RESIDUAL 1e-05
static inline uint16_t od_stretcher_encode_stretcher_sample_fit_residual(double value, bool *clipped)
{
    return (uint16_t)co_quantise(value, OD_STRETCHER_SCALE_STRETCHER_SAMPLE_FIT_RESIDUAL, 0, UINT16_MAX, clipped);
}

/* Every non-constant dictionary value: the communication area, then the
   application and diagnostic objects in index order. Zero until
   co_node_init() restores the defaults (and stored parameters). */
/* clang-format off */
struct od_stretcher_ram {
    co_communication comm; /* 0x1000-0x1FFF, layout in nodes/core/co_comm.h */
    struct od_stretcher_stretcher_sample { /* 0x2000 Stretcher sample */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags stretcher_status */
        int16_t normal_force; /* 0x2000:3, Normal force, INTEGER16, ro, x 0.1 N, PDO */
        int16_t shear_force; /* 0x2000:4, Shear force, INTEGER16, ro, x 0.1 N, PDO */
        int16_t centre_of_force_x; /* 0x2000:5, Centre of force x, INTEGER16, ro, x 1e-05 m, PDO */
        int16_t centre_of_force_y; /* 0x2000:6, Centre of force y, INTEGER16, ro, x 1e-05 m, PDO */
        uint16_t fit_residual; /* 0x2000:7, Fit residual, UNSIGNED16, ro, x 1e-05 V, PDO */
    } stretcher_sample;
    struct od_stretcher_stretcher_push_coefficients { /* 0x2100 Stretcher push coefficients */
        float push_cf_ch1; /* 0x2100:1, Push Cf ch1, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch1; /* 0x2100:2, Push Cx ch1, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch1; /* 0x2100:3, Push Cy ch1, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch1; /* 0x2100:4, Push Cs ch1, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cf_ch2; /* 0x2100:5, Push Cf ch2, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch2; /* 0x2100:6, Push Cx ch2, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch2; /* 0x2100:7, Push Cy ch2, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch2; /* 0x2100:8, Push Cs ch2, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cf_ch3; /* 0x2100:9, Push Cf ch3, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch3; /* 0x2100:10, Push Cx ch3, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch3; /* 0x2100:11, Push Cy ch3, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch3; /* 0x2100:12, Push Cs ch3, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cf_ch4; /* 0x2100:13, Push Cf ch4, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch4; /* 0x2100:14, Push Cx ch4, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch4; /* 0x2100:15, Push Cy ch4, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch4; /* 0x2100:16, Push Cs ch4, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cf_ch5; /* 0x2100:17, Push Cf ch5, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch5; /* 0x2100:18, Push Cx ch5, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch5; /* 0x2100:19, Push Cy ch5, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch5; /* 0x2100:20, Push Cs ch5, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cf_ch6; /* 0x2100:21, Push Cf ch6, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float push_cx_ch6; /* 0x2100:22, Push Cx ch6, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cy_ch6; /* 0x2100:23, Push Cy ch6, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float push_cs_ch6; /* 0x2100:24, Push Cs ch6, REAL32, rw, V/N, range [-1000.0, 1000.0] */
    } stretcher_push_coefficients;
    struct od_stretcher_stretcher_pull_coefficients { /* 0x2101 Stretcher pull coefficients */
        float pull_cf_ch1; /* 0x2101:1, Pull Cf ch1, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch1; /* 0x2101:2, Pull Cx ch1, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch1; /* 0x2101:3, Pull Cy ch1, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch1; /* 0x2101:4, Pull Cs ch1, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cf_ch2; /* 0x2101:5, Pull Cf ch2, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch2; /* 0x2101:6, Pull Cx ch2, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch2; /* 0x2101:7, Pull Cy ch2, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch2; /* 0x2101:8, Pull Cs ch2, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cf_ch3; /* 0x2101:9, Pull Cf ch3, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch3; /* 0x2101:10, Pull Cx ch3, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch3; /* 0x2101:11, Pull Cy ch3, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch3; /* 0x2101:12, Pull Cs ch3, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cf_ch4; /* 0x2101:13, Pull Cf ch4, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch4; /* 0x2101:14, Pull Cx ch4, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch4; /* 0x2101:15, Pull Cy ch4, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch4; /* 0x2101:16, Pull Cs ch4, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cf_ch5; /* 0x2101:17, Pull Cf ch5, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch5; /* 0x2101:18, Pull Cx ch5, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch5; /* 0x2101:19, Pull Cy ch5, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch5; /* 0x2101:20, Pull Cs ch5, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cf_ch6; /* 0x2101:21, Pull Cf ch6, REAL32, rw, V/N, range [-1000.0, 1000.0] */
        float pull_cx_ch6; /* 0x2101:22, Pull Cx ch6, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cy_ch6; /* 0x2101:23, Pull Cy ch6, REAL32, rw, V/(N m), range [-1000.0, 1000.0] */
        float pull_cs_ch6; /* 0x2101:24, Pull Cs ch6, REAL32, rw, V/N, range [-1000.0, 1000.0] */
    } stretcher_pull_coefficients;
    struct od_stretcher_stretcher_configuration { /* 0x2102 Stretcher configuration */
        float offset_ch1; /* 0x2102:1, Offset ch1, REAL32, rw, V, range [-10.0, 10.0] */
        float offset_ch2; /* 0x2102:2, Offset ch2, REAL32, rw, V, range [-10.0, 10.0] */
        float offset_ch3; /* 0x2102:3, Offset ch3, REAL32, rw, V, range [-10.0, 10.0] */
        float offset_ch4; /* 0x2102:4, Offset ch4, REAL32, rw, V, range [-10.0, 10.0] */
        float offset_ch5; /* 0x2102:5, Offset ch5, REAL32, rw, V, range [-10.0, 10.0] */
        float offset_ch6; /* 0x2102:6, Offset ch6, REAL32, rw, V, range [-10.0, 10.0] */
        float channel_lsb; /* 0x2102:7, Channel LSB, REAL32, rw, V/code, range [1e-12, 1.0] */
        uint32_t sample_period; /* 0x2102:8, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
        float anti_alias_cutoff; /* 0x2102:9, Anti-alias cutoff, REAL32, rw, Hz, range [0.0, 100000.0] */
        float cof_force_threshold; /* 0x2102:10, CoF force threshold, REAL32, rw, N, range [0.0, 10000.0] */
        float normal_force_range; /* 0x2102:11, Normal force range, REAL32, rw, N, range [1.0, 10000.0] */
    } stretcher_configuration;
    struct od_stretcher_diagnostic_loopback { /* 0x5000 Diagnostic loopback */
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
struct od_stretcher_constants {
    char manufacturer_device_name[15]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    uint8_t stretcher_sample_highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t stretcher_push_coefficients_highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t stretcher_pull_coefficients_highest_sub_index_supported; /* 0x2101:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t stretcher_configuration_highest_sub_index_supported; /* 0x2102:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_loopback_highest_sub_index_supported; /* 0x5000:0, Highest sub-index supported, UNSIGNED8, const */
    uint8_t diagnostic_pattern[1024]; /* 0x5001:0, Diagnostic pattern, DOMAIN, const */
};
/* clang-format on */

struct od_stretcher {
    struct od_stretcher_ram ram;
};

/* The live values (the application reads and writes od_stretcher.ram.<object>.<entry>). */
extern struct od_stretcher od_stretcher;
/* The defaults, restored at start-up and by NMT reset node / reset communication. */
extern const struct od_stretcher_ram od_stretcher_defaults;
extern const struct od_stretcher_constants od_stretcher_constants;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_stretcher_dictionary;

#endif /* ORAC_OD_STRETCHER_H */
