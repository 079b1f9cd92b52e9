/* generated from protocol/nodes/seat.toml by protocol/generate.py — do not edit */
/* ORAC seat node: seat position, velocity and acceleration relative to the boat */
#ifndef ORAC_OD_SEAT_H
#define ORAC_OD_SEAT_H

#include <stdbool.h>
#include <stdint.h>

#include "co_od.h"

#define OD_SEAT_DEFAULT_NODE_ID 32u
#define OD_SEAT_PRODUCT_CODE 0x00000005u
#define OD_SEAT_REVISION 0x00010000u

#define OD_SEAT_STIMULUS_COLUMN_ENCODER_COUNTS "encoder_counts"

/* [flags.seat_status] bit masks */
#define OD_SEAT_SEAT_STATUS_SENSOR_ABSENT (1u << 0)
#define OD_SEAT_SEAT_STATUS_ENCODER_JUMP (1u << 1)
#define OD_SEAT_SEAT_STATUS_SATURATED (1u << 2)
#define OD_SEAT_SEAT_STATUS_FILTER_RESET (1u << 3)

/* physical value = raw value x scale */
#define OD_SEAT_SCALE_SEAT_SAMPLE_POSITION 0.0001 /* m per count */
#define OD_SEAT_SCALE_SEAT_SAMPLE_VELOCITY 0.0001 /* m/s per count */
#define OD_SEAT_SCALE_SEAT_SAMPLE_ACCELERATION 0.001 /* m/s^2 per count */

/* Every dictionary value, in index order. Strings carry a terminating NUL
   that is not part of the CANopen value. */
struct od_seat_ram {
    uint32_t device_type; /* 0x1000:0, Device type, UNSIGNED32, ro */
    uint8_t error_register; /* 0x1001:0, Error register, UNSIGNED8, ro */
    uint32_t cob_id_sync; /* 0x1005:0, COB-ID SYNC, UNSIGNED32, rw */
    char manufacturer_device_name[10]; /* 0x1008:0, Manufacturer device name, VISIBLE_STRING, const */
    char manufacturer_hardware_version[5]; /* 0x1009:0, Manufacturer hardware version, VISIBLE_STRING, const */
    char manufacturer_software_version[6]; /* 0x100A:0, Manufacturer software version, VISIBLE_STRING, const */
    uint16_t producer_heartbeat_time; /* 0x1017:0, Producer heartbeat time, UNSIGNED16, rw, ms */
    struct od_seat_identity_object { /* 0x1018 Identity object */
        uint8_t highest_sub_index_supported; /* 0x1018:0, Highest sub-index supported, UNSIGNED8, const */
        uint32_t vendor_id; /* 0x1018:1, Vendor-ID, UNSIGNED32, ro */
        uint32_t product_code; /* 0x1018:2, Product code, UNSIGNED32, ro */
        uint32_t revision_number; /* 0x1018:3, Revision number, UNSIGNED32, ro */
        uint32_t serial_number; /* 0x1018:4, Serial number, UNSIGNED32, ro */
    } identity_object;
    struct od_seat_tpdo1_communication_parameter { /* 0x1800 TPDO1 communication parameter */
        uint8_t highest_sub_index_supported; /* 0x1800:0, Highest sub-index supported, UNSIGNED8, const */
        uint32_t cob_id_used_by_tpdo; /* 0x1800:1, COB-ID used by TPDO, UNSIGNED32, rw */
        uint8_t transmission_type; /* 0x1800:2, Transmission type, UNSIGNED8, rw */
        uint16_t inhibit_time; /* 0x1800:3, Inhibit time, UNSIGNED16, rw */
        uint8_t reserved; /* 0x1800:4, Reserved, UNSIGNED8, rw */
        uint16_t event_timer; /* 0x1800:5, Event timer, UNSIGNED16, rw */
        uint8_t sync_start_value; /* 0x1800:6, SYNC start value, UNSIGNED8, rw */
    } tpdo1_communication_parameter;
    struct od_seat_tpdo2_communication_parameter { /* 0x1801 TPDO2 communication parameter */
        uint8_t highest_sub_index_supported; /* 0x1801:0, Highest sub-index supported, UNSIGNED8, const */
        uint32_t cob_id_used_by_tpdo; /* 0x1801:1, COB-ID used by TPDO, UNSIGNED32, rw */
        uint8_t transmission_type; /* 0x1801:2, Transmission type, UNSIGNED8, rw */
        uint16_t inhibit_time; /* 0x1801:3, Inhibit time, UNSIGNED16, rw */
        uint8_t reserved; /* 0x1801:4, Reserved, UNSIGNED8, rw */
        uint16_t event_timer; /* 0x1801:5, Event timer, UNSIGNED16, rw */
        uint8_t sync_start_value; /* 0x1801:6, SYNC start value, UNSIGNED8, rw */
    } tpdo2_communication_parameter;
    struct od_seat_tpdo1_mapping_parameter { /* 0x1A00 TPDO1 mapping parameter */
        uint8_t number_of_mapped_objects; /* 0x1A00:0, Number of mapped objects, UNSIGNED8, rw */
        uint32_t mapped_object_1; /* 0x1A00:1, Mapped object 1, UNSIGNED32, rw */
        uint32_t mapped_object_2; /* 0x1A00:2, Mapped object 2, UNSIGNED32, rw */
        uint32_t mapped_object_3; /* 0x1A00:3, Mapped object 3, UNSIGNED32, rw */
        uint32_t mapped_object_4; /* 0x1A00:4, Mapped object 4, UNSIGNED32, rw */
        uint32_t mapped_object_5; /* 0x1A00:5, Mapped object 5, UNSIGNED32, rw */
    } tpdo1_mapping_parameter;
    struct od_seat_tpdo2_mapping_parameter { /* 0x1A01 TPDO2 mapping parameter */
        uint8_t number_of_mapped_objects; /* 0x1A01:0, Number of mapped objects, UNSIGNED8, rw */
        uint32_t mapped_object_1; /* 0x1A01:1, Mapped object 1, UNSIGNED32, rw */
        uint32_t mapped_object_2; /* 0x1A01:2, Mapped object 2, UNSIGNED32, rw */
    } tpdo2_mapping_parameter;
    struct od_seat_seat_sample { /* 0x2000 Seat sample */
        uint8_t highest_sub_index_supported; /* 0x2000:0, Highest sub-index supported, UNSIGNED8, const */
        uint8_t sync_counter; /* 0x2000:1, SYNC counter, UNSIGNED8, ro, PDO */
        uint8_t status; /* 0x2000:2, Status, UNSIGNED8, ro, PDO, flags seat_status */
        int16_t position; /* 0x2000:3, Position, INTEGER16, ro, x 0.0001 m, PDO */
        int16_t velocity; /* 0x2000:4, Velocity, INTEGER16, ro, x 0.0001 m/s, PDO */
        int16_t acceleration; /* 0x2000:5, Acceleration, INTEGER16, ro, x 0.001 m/s^2, PDO */
        int32_t encoder_counts; /* 0x2000:6, Encoder counts, INTEGER32, ro, counts, PDO */
    } seat_sample;
    struct od_seat_seat_filter_configuration { /* 0x2100 Seat filter configuration */
        uint8_t highest_sub_index_supported; /* 0x2100:0, Highest sub-index supported, UNSIGNED8, const */
        float encoder_scale; /* 0x2100:1, Encoder scale, REAL32, rw, m/count, range [1e-07, 0.1] */
        float natural_frequency; /* 0x2100:2, Natural frequency, REAL32, rw, rad/s, range [0.01, 100.0] */
        float damping_ratio; /* 0x2100:3, Damping ratio, REAL32, rw, 1, range [0.0, 10.0] */
        float process_noise_q; /* 0x2100:4, Process noise Q, REAL32, rw, m^2/s^7, range [0.0, 1000000000000.0] */
        float measurement_noise_r; /* 0x2100:5, Measurement noise R, REAL32, rw, m^2, range [1e-15, 1.0] */
        uint32_t sample_period; /* 0x2100:6, Sample period, UNSIGNED32, rw, us, range [100, 1000000] */
    } seat_filter_configuration;
};

struct od_seat {
    struct od_seat_ram ram;
};

/* The live values (the application reads and writes od_seat.ram.<object>.<entry>). */
extern struct od_seat od_seat;
/* The defaults, restored by NMT reset node / reset communication. */
extern const struct od_seat_ram od_seat_defaults;
/* The table nodes/core searches (co_od_find), sorted by index and subindex. */
extern const co_od od_seat_dictionary;

#endif /* ORAC_OD_SEAT_H */
