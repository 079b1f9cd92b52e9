/* generated from protocol/nodes/seat.toml by protocol/generate.py — do not edit */
/* ORAC seat node: seat position, velocity and acceleration relative to the boat */
#include "od_seat.h"

#include <stddef.h>

/* clang-format off */
const struct od_seat_ram od_seat_defaults = {
    0u, /* 0x1000 */
    0u, /* 0x1001 */
    0x80u, /* 0x1005 */
    "ORAC seat", /* 0x1008 */
    "host", /* 0x1009 */
    "0.1.0", /* 0x100A */
    0x3E8u, /* 0x1017 */
    {4u, 0x4F524143u, 5u, 0x10000u, 0u}, /* 0x1018 */
    {6u, 0x180u, 1u, 0u, 0u, 0u, 0u}, /* 0x1800 */
    {6u, 0x280u, 1u, 0u, 0u, 0u, 0u}, /* 0x1801 */
    {5u, 0x20000108u, 0x20000208u, 0x20000310u, 0x20000410u, 0x20000510u}, /* 0x1A00 */
    {2u, 0x20000108u, 0x20000620u}, /* 0x1A01 */
    {6u, 0u, 0u, 0, 0, 0, 0}, /* 0x2000 */
    {6u, 9.999999747378752e-05f, 4.0f, 9.999999747378752e-05f, 1000000.0f, 9.999999717180685e-10f, 0x2710u}, /* 0x2100 */
};

struct od_seat od_seat = {{
        0u, /* 0x1000 */
        0u, /* 0x1001 */
        0x80u, /* 0x1005 */
        "ORAC seat", /* 0x1008 */
        "host", /* 0x1009 */
        "0.1.0", /* 0x100A */
        0x3E8u, /* 0x1017 */
        {4u, 0x4F524143u, 5u, 0x10000u, 0u}, /* 0x1018 */
        {6u, 0x180u, 1u, 0u, 0u, 0u, 0u}, /* 0x1800 */
        {6u, 0x280u, 1u, 0u, 0u, 0u, 0u}, /* 0x1801 */
        {5u, 0x20000108u, 0x20000208u, 0x20000310u, 0x20000410u, 0x20000510u}, /* 0x1A00 */
        {2u, 0x20000108u, 0x20000620u}, /* 0x1A01 */
        {6u, 0u, 0u, 0, 0, 0, 0}, /* 0x2000 */
        {6u, 9.999999747378752e-05f, 4.0f, 9.999999747378752e-05f, 1000000.0f, 9.999999717180685e-10f, 0x2710u}, /* 0x2100 */
}};

static const float min_2100_1 = 1.0000000116860974e-07f;
static const float max_2100_1 = 0.10000000149011612f;
static const co_od_limits limits_2100_1 = {&min_2100_1, &max_2100_1};
static const float min_2100_2 = 0.009999999776482582f;
static const float max_2100_2 = 100.0f;
static const co_od_limits limits_2100_2 = {&min_2100_2, &max_2100_2};
static const float min_2100_3 = 0.0f;
static const float max_2100_3 = 10.0f;
static const co_od_limits limits_2100_3 = {&min_2100_3, &max_2100_3};
static const float min_2100_4 = 0.0f;
static const float max_2100_4 = 999999995904.0f;
static const co_od_limits limits_2100_4 = {&min_2100_4, &max_2100_4};
static const float min_2100_5 = 1.0000000036274937e-15f;
static const float max_2100_5 = 1.0f;
static const co_od_limits limits_2100_5 = {&min_2100_5, &max_2100_5};
static const uint32_t min_2100_6 = 0x64u;
static const uint32_t max_2100_6 = 0xF4240u;
static const co_od_limits limits_2100_6 = {&min_2100_6, &max_2100_6};

static const co_od_entry entries[] = {
    {0x1000u, 0u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE, 4u, &od_seat.ram.device_type, NULL},
    {0x1001u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE, 1u, &od_seat.ram.error_register, NULL},
    {0x1005u, 0u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.cob_id_sync, NULL},
    {0x1008u, 0u, 0x09u /* VISIBLE_STRING */, CO_OD_READABLE | CO_OD_CONSTANT, 9u, od_seat.ram.manufacturer_device_name, NULL},
    {0x1009u, 0u, 0x09u /* VISIBLE_STRING */, CO_OD_READABLE | CO_OD_CONSTANT, 4u, od_seat.ram.manufacturer_hardware_version, NULL},
    {0x100Au, 0u, 0x09u /* VISIBLE_STRING */, CO_OD_READABLE | CO_OD_CONSTANT, 5u, od_seat.ram.manufacturer_software_version, NULL},
    {0x1017u, 0u, 0x06u /* UNSIGNED16 */, CO_OD_READABLE | CO_OD_WRITABLE, 2u, &od_seat.ram.producer_heartbeat_time, NULL},
    {0x1018u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_CONSTANT, 1u, &od_seat.ram.identity_object.highest_sub_index_supported, NULL},
    {0x1018u, 1u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE, 4u, &od_seat.ram.identity_object.vendor_id, NULL},
    {0x1018u, 2u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE, 4u, &od_seat.ram.identity_object.product_code, NULL},
    {0x1018u, 3u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE, 4u, &od_seat.ram.identity_object.revision_number, NULL},
    {0x1018u, 4u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE, 4u, &od_seat.ram.identity_object.serial_number, NULL},
    {0x1800u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_CONSTANT, 1u, &od_seat.ram.tpdo1_communication_parameter.highest_sub_index_supported, NULL},
    {0x1800u, 1u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_communication_parameter.cob_id_used_by_tpdo, NULL},
    {0x1800u, 2u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo1_communication_parameter.transmission_type, NULL},
    {0x1800u, 3u, 0x06u /* UNSIGNED16 */, CO_OD_READABLE | CO_OD_WRITABLE, 2u, &od_seat.ram.tpdo1_communication_parameter.inhibit_time, NULL},
    {0x1800u, 4u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo1_communication_parameter.reserved, NULL},
    {0x1800u, 5u, 0x06u /* UNSIGNED16 */, CO_OD_READABLE | CO_OD_WRITABLE, 2u, &od_seat.ram.tpdo1_communication_parameter.event_timer, NULL},
    {0x1800u, 6u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo1_communication_parameter.sync_start_value, NULL},
    {0x1801u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_CONSTANT, 1u, &od_seat.ram.tpdo2_communication_parameter.highest_sub_index_supported, NULL},
    {0x1801u, 1u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo2_communication_parameter.cob_id_used_by_tpdo, NULL},
    {0x1801u, 2u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo2_communication_parameter.transmission_type, NULL},
    {0x1801u, 3u, 0x06u /* UNSIGNED16 */, CO_OD_READABLE | CO_OD_WRITABLE, 2u, &od_seat.ram.tpdo2_communication_parameter.inhibit_time, NULL},
    {0x1801u, 4u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo2_communication_parameter.reserved, NULL},
    {0x1801u, 5u, 0x06u /* UNSIGNED16 */, CO_OD_READABLE | CO_OD_WRITABLE, 2u, &od_seat.ram.tpdo2_communication_parameter.event_timer, NULL},
    {0x1801u, 6u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo2_communication_parameter.sync_start_value, NULL},
    {0x1A00u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo1_mapping_parameter.number_of_mapped_objects, NULL},
    {0x1A00u, 1u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_mapping_parameter.mapped_object_1, NULL},
    {0x1A00u, 2u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_mapping_parameter.mapped_object_2, NULL},
    {0x1A00u, 3u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_mapping_parameter.mapped_object_3, NULL},
    {0x1A00u, 4u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_mapping_parameter.mapped_object_4, NULL},
    {0x1A00u, 5u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo1_mapping_parameter.mapped_object_5, NULL},
    {0x1A01u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_WRITABLE, 1u, &od_seat.ram.tpdo2_mapping_parameter.number_of_mapped_objects, NULL},
    {0x1A01u, 1u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo2_mapping_parameter.mapped_object_1, NULL},
    {0x1A01u, 2u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.tpdo2_mapping_parameter.mapped_object_2, NULL},
    {0x2000u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_CONSTANT, 1u, &od_seat.ram.seat_sample.highest_sub_index_supported, NULL},
    {0x2000u, 1u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 1u, &od_seat.ram.seat_sample.sync_counter, NULL},
    {0x2000u, 2u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 1u, &od_seat.ram.seat_sample.status, NULL},
    {0x2000u, 3u, 0x03u /* INTEGER16 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 2u, &od_seat.ram.seat_sample.position, NULL},
    {0x2000u, 4u, 0x03u /* INTEGER16 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 2u, &od_seat.ram.seat_sample.velocity, NULL},
    {0x2000u, 5u, 0x03u /* INTEGER16 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 2u, &od_seat.ram.seat_sample.acceleration, NULL},
    {0x2000u, 6u, 0x04u /* INTEGER32 */, CO_OD_READABLE | CO_OD_PDO_MAPPABLE, 4u, &od_seat.ram.seat_sample.encoder_counts, NULL},
    {0x2100u, 0u, 0x05u /* UNSIGNED8 */, CO_OD_READABLE | CO_OD_CONSTANT, 1u, &od_seat.ram.seat_filter_configuration.highest_sub_index_supported, NULL},
    {0x2100u, 1u, 0x08u /* REAL32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.encoder_scale, &limits_2100_1},
    {0x2100u, 2u, 0x08u /* REAL32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.natural_frequency, &limits_2100_2},
    {0x2100u, 3u, 0x08u /* REAL32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.damping_ratio, &limits_2100_3},
    {0x2100u, 4u, 0x08u /* REAL32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.process_noise_q, &limits_2100_4},
    {0x2100u, 5u, 0x08u /* REAL32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.measurement_noise_r, &limits_2100_5},
    {0x2100u, 6u, 0x07u /* UNSIGNED32 */, CO_OD_READABLE | CO_OD_WRITABLE, 4u, &od_seat.ram.seat_filter_configuration.sample_period, &limits_2100_6},
};
/* clang-format on */

const co_od od_seat_dictionary = {
    entries,
    49u,
    &od_seat.ram,
    &od_seat_defaults,
};
