/*
 * CiA 301 behaviour of the core on the generated seat dictionary, through a
 * fake port: OD access, SDO server (scripted request -> response, abort
 * codes), NMT state machine and heartbeat, SYNC -> TPDO contents.
 */
#include <string.h>

#include "fake_port.h"
#include "seat_app.h"
#include "test.h"

#define NODE_ID 0x20u
#define SDO_RX (0x600u + NODE_ID)
#define SDO_TX (0x580u + NODE_ID)

static fake_port port;
static seat_app app;
static int32_t encoder_counts;
static int encoder_result;

static int read_encoder(void *context, int32_t *counts)
{
    (void)context;
    *counts = encoder_counts;
    return encoder_result;
}

static void start_node(void)
{
    memset(&port, 0, sizeof port);
    co_port interface = fake_port_interface(&port);
    seat_inputs inputs = {NULL, read_encoder, NULL};
    encoder_counts = 0;
    encoder_result = SEAT_INPUT_OK;
    CHECK_EQ(seat_app_init(&app, &interface, &inputs, NODE_ID), CO_OK);
}

static void nmt(uint8_t command, uint8_t target)
{
    uint8_t data[2] = {command, target};
    co_frame frame = make_frame(0x000, 2, data);
    CHECK_EQ(co_node_receive(&app.node, &frame, 0), CO_OK);
}

static void sync_frame(int with_counter, uint8_t counter, co_time_us at)
{
    co_frame frame = make_frame(0x080, with_counter ? 1u : 0u, &counter);
    CHECK_EQ(co_node_receive(&app.node, &frame, at), CO_OK);
}

/* One SDO exchange: returns the response (id 0 if none was sent). */
static co_frame sdo(const uint8_t request[8])
{
    fake_port_clear(&port);
    co_frame frame = make_frame(SDO_RX, 8, request);
    CHECK_EQ(co_node_receive(&app.node, &frame, 0), CO_OK);
    co_frame response;
    memset(&response, 0, sizeof response);
    if (port.count == 1) {
        response = port.sent[0];
    }
    CHECK_EQ(port.count, 1);
    return response;
}

static uint32_t u32(const uint8_t *data)
{
    return (uint32_t)data[0] | ((uint32_t)data[1] << 8) | ((uint32_t)data[2] << 16) | ((uint32_t)data[3] << 24);
}

static uint32_t upload(uint16_t index, uint8_t sub, uint32_t *value)
{
    uint8_t request[8] = {0x40, (uint8_t)index, (uint8_t)(index >> 8), sub, 0, 0, 0, 0};
    co_frame response = sdo(request);
    CHECK_EQ(response.id, SDO_TX);
    CHECK_EQ(response.length, 8);
    CHECK_EQ(response.data[1] | (response.data[2] << 8), index);
    CHECK_EQ(response.data[3], sub);
    if (response.data[0] == 0x80u) {
        return u32(&response.data[4]);
    }
    CHECK_EQ(response.data[0] & 0xE3u, 0x43u); /* expedited, size indicated */
    unsigned length = 4u - ((response.data[0] >> 2) & 3u);
    *value = 0;
    for (unsigned i = 0; i < length; i++) {
        *value |= (uint32_t)response.data[4 + i] << (8u * i);
    }
    return 0;
}

/* Expedited download of `length` bytes; returns the abort code or 0. */
static uint32_t download(uint16_t index, uint8_t sub, uint32_t value, unsigned length)
{
    uint8_t request[8] = {(uint8_t)(0x23u | ((4u - length) << 2)), (uint8_t)index, (uint8_t)(index >> 8), sub,
                          (uint8_t)value, (uint8_t)(value >> 8), (uint8_t)(value >> 16), (uint8_t)(value >> 24)};
    co_frame response = sdo(request);
    CHECK_EQ(response.id, SDO_TX);
    if (response.data[0] == 0x80u) {
        return u32(&response.data[4]);
    }
    CHECK_EQ(response.data[0], 0x60);
    return 0;
}

static uint32_t float_bits(float value)
{
    uint32_t bits;
    memcpy(&bits, &value, 4);
    return bits;
}

static void test_od(void)
{
    const co_od *od = &od_seat_dictionary;
    const co_od_entry *entry = NULL;
    co_od_restore_defaults(od, 0x1000, 0x9FFF, NODE_ID); /* the RAM is zero until a node restores it */
    CHECK_EQ(co_od_find(od, 0x1018, 1, &entry), CO_OK);
    CHECK_EQ(entry->type, CO_OD_UNSIGNED32);
    CHECK(co_od_data(od, entry) == &od_seat.ram.comm.identity[0]);
    CHECK_EQ(co_od_find(od, 0x1018, 9, &entry), CO_ERR_OD_NO_SUB);
    CHECK_EQ(co_od_find(od, 0x1020, 0, &entry), CO_ERR_OD_NO_OBJECT);
    CHECK_EQ(co_od_find(od, 0x0FFF, 0, &entry), CO_ERR_OD_NO_OBJECT);
    CHECK_EQ(co_od_find(od, 0x2100, 6, &entry), CO_OK);
    /* both tables (the core's communication area, the node's own) are sorted: every entry is found by
     * binary search, in one table only, and numbered in (index, sub) order */
    CHECK_EQ(co_od_count(od), CO_COMM_ENTRY_COUNT + od->entry_count);
    for (uint16_t i = 0; i < co_od_count(od); i++) {
        const co_od_entry *at = co_od_entry_at(od, i);
        const co_od_entry *found = NULL;
        CHECK_EQ(co_od_find(od, at->index, at->sub, &found), CO_OK);
        CHECK(found == at);
        CHECK_EQ(co_od_position(od, at), i);
    }
    CHECK_EQ(co_od_find(od, 0x1008, 0, &entry), CO_OK); /* the device name: the node's own table */
    CHECK(co_od_data(od, entry) == od_seat_constants.manufacturer_device_name);
    CHECK_EQ(co_od_find(od, 0x1008, 1, &entry), CO_ERR_OD_NO_SUB);
    CHECK_EQ(co_od_find(od, 0x1009, 0, &entry), CO_OK); /* the version strings: the core's */
    CHECK_EQ(entry->size, 4u);
    uint8_t bytes[8];
    size_t length = 0;
    CHECK_EQ(co_od_find(od, 0x1018, 1, &entry), CO_OK);
    CHECK_EQ(co_od_read(od, entry, bytes, sizeof bytes, &length), CO_OK);
    CHECK_EQ(length, 4);
    CHECK_EQ(u32(bytes), 0x4F524143u); /* little-endian "ORAC" vendor id */
    CHECK_EQ(co_od_read(od, entry, bytes, 3, &length), CO_ERR_OD_LENGTH);
    /* range checks on a REAL32 with limits */
    CHECK_EQ(co_od_find(od, 0x2100, 2, &entry), CO_OK);
    uint32_t bits = float_bits(200.0f);
    memcpy(bytes, &bits, 4);
    CHECK_EQ(co_od_write(od, entry, bytes, 4), CO_ERR_OD_VALUE_HIGH);
    bits = float_bits(0.001f);
    memcpy(bytes, &bits, 4);
    CHECK_EQ(co_od_write(od, entry, bytes, 4), CO_ERR_OD_VALUE_LOW);
    bits = 0x7FC00000u; /* NaN */
    memcpy(bytes, &bits, 4);
    CHECK_EQ(co_od_write(od, entry, bytes, 4), CO_ERR_OD_VALUE_INVALID);
    bits = float_bits(2.5f);
    memcpy(bytes, &bits, 4);
    CHECK_EQ(co_od_write(od, entry, bytes, 3), CO_ERR_OD_LENGTH);
    CHECK_EQ(co_od_write(od, entry, bytes, 4), CO_OK);
    CHECK(od_seat.ram.seat_filter_configuration.natural_frequency == 2.5f);
    co_od_restore_defaults(od, 0x2000, 0x9FFF, NODE_ID);
    CHECK(od_seat.ram.seat_filter_configuration.natural_frequency == 4.0f);
    CHECK_EQ(co_od_find(od, 0x1017, 0, &entry), CO_OK);
    CHECK(co_od_data(od, entry) == &od_seat.ram.comm.producer_heartbeat_time_ms);
}

static void test_bootup_and_nmt(void)
{
    start_node();
    CHECK_EQ(port.count, 1);
    CHECK_EQ(port.sent[0].id, 0x720);
    CHECK_EQ(port.sent[0].length, 1);
    CHECK_EQ(port.sent[0].data[0], 0x00);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_PRE_OPERATIONAL);
    /* the pre-defined connection set: node id added to the TPDO COB-IDs */
    CHECK_EQ(od_seat.ram.comm.tpdo_communication[0].cob_id, 0x1A0);
    CHECK_EQ(od_seat.ram.comm.tpdo_communication[1].cob_id, 0x2A0);

    /* heartbeat every 1000 ms, nothing before */
    fake_port_clear(&port);
    uint32_t next_us = 0;
    co_node_process(&app.node, 999000, &next_us);
    CHECK_EQ(port.count, 0);
    CHECK_EQ(next_us, 1000);
    co_node_process(&app.node, 1000, &next_us);
    CHECK_EQ(port.count, 1);
    CHECK_EQ(port.sent[0].id, 0x720);
    CHECK_EQ(port.sent[0].data[0], 0x7F);
    CHECK_EQ(next_us, 1000000);

    /* NMT for another node: ignored; for us / broadcast: state changes, heartbeat at once */
    fake_port_clear(&port);
    nmt(0x01, 0x21);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_PRE_OPERATIONAL);
    CHECK_EQ(port.count, 0);
    nmt(0x01, NODE_ID);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_OPERATIONAL);
    CHECK_EQ(port.count, 1);
    CHECK_EQ(port.sent[0].data[0], 0x05);
    nmt(0x02, 0);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_STOPPED);
    CHECK_EQ(port.sent[1].data[0], 0x04);
    /* SDO is not served while STOPPED */
    uint8_t request[8] = {0x40, 0x18, 0x10, 1, 0, 0, 0, 0};
    co_frame frame = make_frame(SDO_RX, 8, request);
    fake_port_clear(&port);
    (void)co_node_receive(&app.node, &frame, 0);
    CHECK_EQ(port.count, 0);
    nmt(0x80, NODE_ID);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_PRE_OPERATIONAL);
    /* unknown command and wrong length: ignored, the latter counted */
    nmt(0x07, NODE_ID);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_PRE_OPERATIONAL);
    co_frame short_frame = make_frame(0x000, 1, request);
    (void)co_node_receive(&app.node, &short_frame, 0);
    CHECK_EQ(app.node.err.rx_malformed, 1);

    /* reset communication: comm defaults back, boot-up again; application values kept */
    CHECK_EQ(download(0x1017, 0, 250, 2), 0);
    CHECK_EQ(download(0x2100, 2, float_bits(2.0f), 4), 0);
    fake_port_clear(&port);
    nmt(0x82, NODE_ID);
    CHECK_EQ(port.count, 1);
    CHECK_EQ(port.sent[0].id, 0x720);
    CHECK_EQ(port.sent[0].data[0], 0x00);
    CHECK_EQ(od_seat.ram.comm.producer_heartbeat_time_ms, 1000);
    CHECK_EQ(od_seat.ram.comm.tpdo_communication[0].cob_id, 0x1A0);
    CHECK(od_seat.ram.seat_filter_configuration.natural_frequency == 2.0f);
    /* reset node: application defaults too */
    nmt(0x81, 0);
    CHECK(od_seat.ram.seat_filter_configuration.natural_frequency == 4.0f);
    CHECK_EQ(co_node_state(&app.node), CO_NMT_PRE_OPERATIONAL);

    /* a refused transmission is counted, not lost silently */
    port.refuse = 1;
    nmt(0x01, NODE_ID);
    CHECK_EQ(app.node.err.tx_overflow, 1);
}

static void test_sdo(void)
{
    start_node();
    uint32_t value = 0;
    CHECK_EQ(upload(0x1018, 1, &value), 0);
    CHECK_EQ(value, 0x4F524143u);
    CHECK_EQ(upload(0x1018, 0, &value), 0);
    CHECK_EQ(value, 4);
    CHECK_EQ(upload(0x1017, 0, &value), 0);
    CHECK_EQ(value, 1000);
    CHECK_EQ(upload(0x2100, 6, &value), 0);
    CHECK_EQ(value, 10000);
    CHECK_EQ(upload(0x2100, 1, &value), 0);
    CHECK_EQ(value, float_bits(1e-4f));
    CHECK_EQ(upload(0x1800, 1, &value), 0);
    CHECK_EQ(value, 0x1A0);

    /* aborts */
    CHECK_EQ(upload(0x1234, 0, &value), 0x06020000u);      /* no object */
    CHECK_EQ(upload(0x1018, 7, &value), 0x06090011u);      /* no subindex */
    CHECK_EQ(download(0x1018, 1, 5, 4), 0x06010002u);      /* read-only */
    CHECK_EQ(download(0x1018, 0, 5, 1), 0x06010002u);      /* const */
    CHECK_EQ(download(0x2000, 3, 5, 2), 0x06010002u);      /* process data is ro */
    CHECK_EQ(download(0x1017, 0, 5, 4), 0x06070010u);      /* UNSIGNED16 written with 4 bytes */
    CHECK_EQ(download(0x2100, 6, 50, 4), 0x06090032u);     /* below min 100 us */
    CHECK_EQ(download(0x2100, 6, 2000000, 4), 0x06090031u);/* above max */
    CHECK_EQ(download(0x2100, 2, 0x7FC00000u, 4), 0x06090030u); /* NaN */
    CHECK_EQ(download(0x1800, 2, 241, 1), 0x06090030u);    /* reserved transmission type */
    CHECK_EQ(download(0x1800, 1, 0x1B0, 4), 0x06090030u);  /* COB-ID change while valid */
    CHECK_EQ(download(0x1005, 0, 0x40000080u, 4), 0x06090030u); /* SYNC producer bit */
    CHECK_EQ(download(0x1A00, 1, 0x20000120u, 4), 0x06010000u); /* mapping while the PDO is valid */
    CHECK_EQ(download(0x1A00, 0, 9, 1), 0x06010000u);      /* likewise */

    /* block upload with block size 0; unknown command specifier 7 */
    uint8_t block[8] = {0xA4, 0x18, 0x10, 1, 0, 0, 0, 0};
    co_frame response = sdo(block);
    CHECK_EQ(response.data[0], 0x80);
    CHECK_EQ(u32(&response.data[4]), 0x05040002u);
    uint8_t unknown[8] = {0xE0, 0x18, 0x10, 1, 0, 0, 0, 0};
    response = sdo(unknown);
    CHECK_EQ(u32(&response.data[4]), 0x05040001u);
    uint8_t segmented[8] = {0x21, 0x17, 0x10, 0, 2, 0, 0, 0};
    response = sdo(segmented);
    CHECK_EQ(response.data[0], 0x60); /* segmented download initiated; the abort below ends it */
    /* client abort: no response; short frame: ignored and counted */
    uint8_t abort_request[8] = {0x80, 0x18, 0x10, 1, 0, 0, 0, 0x08};
    fake_port_clear(&port);
    co_frame frame = make_frame(SDO_RX, 8, abort_request);
    (void)co_node_receive(&app.node, &frame, 0);
    frame = make_frame(SDO_RX, 4, abort_request);
    (void)co_node_receive(&app.node, &frame, 0);
    CHECK_EQ(port.count, 0);
    CHECK_EQ(app.node.err.rx_malformed, 1);

    /* successful writes: 1, 2 and 4 bytes, and size-not-indicated expedited */
    CHECK_EQ(download(0x1017, 0, 100, 2), 0);
    CHECK_EQ(od_seat.ram.comm.producer_heartbeat_time_ms, 100);
    CHECK_EQ(download(0x2100, 6, 20000, 4), 0);
    CHECK_EQ(od_seat.ram.seat_filter_configuration.sample_period, 20000);
    CHECK_EQ(download(0x2100, 2, float_bits(1.0f), 4), 0);
    CHECK(od_seat.ram.seat_filter_configuration.natural_frequency == 1.0f);
    uint8_t unsized[8] = {0x22, 0x17, 0x10, 0, 0xF4, 0x01, 0, 0};
    response = sdo(unsized);
    CHECK_EQ(response.data[0], 0x60);
    CHECK_EQ(od_seat.ram.comm.producer_heartbeat_time_ms, 500);
    /* the heartbeat picks up a new period at once */
    fake_port_clear(&port);
    uint32_t next_us = 0;
    co_node_process(&app.node, 0, &next_us);
    CHECK_EQ(next_us, 500000);
    /* PDO COB-ID may change once the PDO is invalid */
    CHECK_EQ(download(0x1800, 1, 0x800001A0u, 4), 0);
    CHECK_EQ(download(0x1800, 1, 0x800001B0u, 4), 0);
    CHECK_EQ(download(0x1800, 1, 0x000001B0u, 4), 0);
    CHECK_EQ(download(0x1800, 2, 2, 1), 0);
}

static void test_sync_tpdo(void)
{
    start_node();
    /* not OPERATIONAL: SYNC produces nothing and consumes no sample */
    fake_port_clear(&port);
    sync_frame(1, 1, 1000);
    CHECK_EQ(port.count, 0);
    nmt(0x01, NODE_ID);
    fake_port_clear(&port);

    encoder_counts = 1234; /* 0.1234 m at 1e-4 m/count */
    sync_frame(1, 5, 123456789u);
    CHECK_EQ(app.node.sync.counter, 5);
    CHECK_EQ(app.node.sync.rx_time_us, 123456789u);
    CHECK_EQ(port.count, 2);
    const co_frame *tpdo1 = &port.sent[0];
    const co_frame *tpdo2 = &port.sent[1];
    CHECK_EQ(tpdo1->id, 0x1A0);
    CHECK_EQ(tpdo1->length, 8);
    CHECK_EQ(tpdo1->data[0], 5);                                  /* SYNC counter */
    CHECK_EQ(tpdo1->data[1], OD_SEAT_SEAT_STATUS_FILTER_RESET);   /* first sample after start */
    CHECK_EQ((int16_t)(tpdo1->data[2] | (tpdo1->data[3] << 8)), 1234); /* 0.1 mm */
    CHECK_EQ((int16_t)(tpdo1->data[4] | (tpdo1->data[5] << 8)), 0);
    CHECK_EQ((int16_t)(tpdo1->data[6] | (tpdo1->data[7] << 8)), 0);
    CHECK_EQ(tpdo2->id, 0x2A0);
    CHECK_EQ(tpdo2->length, 5);
    CHECK_EQ(tpdo2->data[0], 5);
    CHECK_EQ((int32_t)u32(&tpdo2->data[1]), 1234);

    /* moving at 1 count per SYNC = 1e-4 m / 10 ms = 0.01 m/s: velocity converges towards 100 (0.1 mm/s) */
    for (int k = 1; k <= 300; k++) {
        fake_port_clear(&port);
        encoder_counts = 1234 + k;
        sync_frame(1, (uint8_t)(1 + (k % 240)), 0);
    }
    int16_t velocity = (int16_t)(port.sent[0].data[4] | (port.sent[0].data[5] << 8));
    CHECK(velocity >= 95 && velocity <= 105);
    CHECK_EQ(port.sent[0].data[1], 0);

    /* SYNC without counter byte: counter 0 in the PDOs */
    fake_port_clear(&port);
    sync_frame(0, 0, 0);
    CHECK_EQ(port.count, 2);
    CHECK_EQ(port.sent[0].data[0], 0);
    CHECK_EQ(port.sent[1].data[0], 0);

    /* a jump no seat can make (10 cm in 10 ms) */
    fake_port_clear(&port);
    encoder_counts += 1000;
    sync_frame(1, 9, 0);
    CHECK(port.sent[0].data[1] & OD_SEAT_SEAT_STATUS_ENCODER_JUMP);
    /* beyond int16 at a plausible speed (20 counts = 2 mm per 10 ms): position clipped, saturated */
    int saturated = 0;
    while (encoder_counts < 40000) {
        fake_port_clear(&port);
        encoder_counts += 20;
        sync_frame(1, 10, 0);
        saturated |= port.sent[0].data[1] & OD_SEAT_SEAT_STATUS_SATURATED;
    }
    CHECK(saturated);
    CHECK_EQ((int16_t)(port.sent[0].data[2] | (port.sent[0].data[3] << 8)), 32767);
    CHECK_EQ((int32_t)u32(&port.sent[1].data[1]), encoder_counts);

    /* sensor absent: flagged, values zero, then filter_reset when it returns */
    fake_port_clear(&port);
    encoder_result = SEAT_INPUT_ABSENT;
    sync_frame(1, 11, 0);
    CHECK_EQ(port.sent[0].data[1], OD_SEAT_SEAT_STATUS_SENSOR_ABSENT);
    CHECK_EQ(port.sent[0].data[2] | port.sent[0].data[3], 0);
    fake_port_clear(&port);
    encoder_result = SEAT_INPUT_OK;
    encoder_counts = 100;
    sync_frame(1, 12, 0);
    CHECK(port.sent[0].data[1] & OD_SEAT_SEAT_STATUS_FILTER_RESET);
    CHECK((port.sent[0].data[1] & OD_SEAT_SEAT_STATUS_SENSOR_ABSENT) == 0);

    /* a malformed SYNC (2 bytes) is counted, nothing is sent */
    fake_port_clear(&port);
    uint8_t two[2] = {1, 2};
    co_frame bad = make_frame(0x080, 2, two);
    (void)co_node_receive(&app.node, &bad, 0);
    CHECK_EQ(port.count, 0);
    CHECK_EQ(app.node.err.rx_malformed, 1);

    /* transmission type 2: TPDO1 at every second SYNC, counted from the start */
    nmt(0x80, NODE_ID);
    CHECK_EQ(download(0x1800, 2, 2, 1), 0);
    nmt(0x01, NODE_ID);
    int tpdo1_count = 0;
    for (int k = 0; k < 6; k++) {
        fake_port_clear(&port);
        sync_frame(1, (uint8_t)(k + 1), 0);
        for (int i = 0; i < port.count; i++) {
            tpdo1_count += (port.sent[i].id == 0x1A0) ? 1 : 0;
        }
    }
    CHECK_EQ(tpdo1_count, 3);
    /* disabled PDO (COB-ID bit 31): silent */
    CHECK_EQ(download(0x1801, 1, 0x800002A0u, 4), 0);
    fake_port_clear(&port);
    sync_frame(1, 1, 0);
    for (int i = 0; i < port.count; i++) {
        CHECK(port.sent[i].id != 0x2A0);
    }
    /* filter parameters are applied at the start: the new sample period changes the jump threshold */
    CHECK(app.jump_threshold_m > 0.049 && app.jump_threshold_m < 0.051);
}

/* Each object's own write rules, called directly (co_node routes SDO downloads to them by index). */
static void test_object_rules(void)
{
    co_communication comm;
    memset(&comm, 0, sizeof comm);
    co_sync sync;
    co_sync_init(&sync, &comm);
    CHECK_EQ(co_sync_check_write(&sync, 0x1005u, 0x80u), CO_OK);
    CHECK_EQ(co_sync_check_write(&sync, 0x1005u, 0x40000080u), CO_ERR_OD_VALUE_INVALID); /* generate: not here */
    CHECK_EQ(co_sync_check_write(&sync, 0x1005u, 0x20000080u), CO_ERR_OD_VALUE_INVALID); /* 29-bit */
    CHECK_EQ(co_sync_check_write(&sync, 0x1019u, 0u), CO_OK);
    CHECK_EQ(co_sync_check_write(&sync, 0x1019u, 1u), CO_ERR_OD_VALUE_INVALID);
    CHECK_EQ(co_sync_check_write(&sync, 0x1019u, 240u), CO_OK);
    CHECK_EQ(co_sync_check_write(&sync, 0x1019u, 241u), CO_ERR_OD_VALUE_INVALID);
    comm.communication_cycle_period_us = 10000u;
    CHECK_EQ(co_sync_check_write(&sync, 0x1019u, 2u), CO_ERR_DEVICE_STATE); /* only while 0x1006 is 0 */
    CHECK_EQ(co_sync_check_write(&sync, 0x2000u, 0xFFFFFFFFu), CO_OK);        /* not its index */

    CHECK_EQ(co_time_check_write(0x1012u, 0x80000100u), CO_OK);
    CHECK_EQ(co_time_check_write(0x1012u, 0x40000100u), CO_ERR_OD_VALUE_INVALID); /* producer */
    CHECK_EQ(co_time_check_write(0x1012u, 0x00000800u), CO_ERR_OD_VALUE_INVALID); /* beyond 11 bits */

    co_emcy emcy;
    co_emcy_init(&emcy, &comm);
    CHECK_EQ(co_emcy_check_write(&emcy, 0x1014u, 0x80000085u), CO_OK);
    CHECK_EQ(co_emcy_check_write(&emcy, 0x1014u, 0x40000085u), CO_ERR_OD_VALUE_INVALID);
    comm.error_field[0] = 0x8130u;
    comm.error_count = 1u;
    CHECK_EQ(co_emcy_check_read(&emcy, 0x1003u, 1u), CO_OK);
    CHECK_EQ(co_emcy_check_read(&emcy, 0x1003u, 2u), CO_ERR_NO_DATA);
    CHECK_EQ(co_emcy_check_write(&emcy, 0x1003u, 1u), CO_ERR_OD_VALUE_INVALID);
    CHECK_EQ(comm.error_count, 1u);
    CHECK_EQ(co_emcy_check_write(&emcy, 0x1003u, 0u), CO_WRITE_HANDLED); /* clears the history */
    CHECK_EQ(comm.error_count, 0u);
    CHECK_EQ(comm.error_field[0], 0u);

    uint32_t consumers[CO_HEARTBEAT_CONSUMERS] = {(3u << 16) | 500u, 0u, 0u, 0u};
    co_hb_consumer consumer;
    co_hb_consumer_init(&consumer, consumers);
    CHECK_EQ(co_hb_consumer_check_write(&consumer, 2u, (3u << 16) | 200u), CO_ERR_INCOMPATIBLE); /* node 3 twice */
    CHECK_EQ(co_hb_consumer_check_write(&consumer, 2u, (4u << 16) | 200u), CO_OK);
}

int main(void)
{
    test_object_rules();
    test_od();
    test_bootup_and_nmt();
    test_sdo();
    test_sync_tpdo();
    return test_result("test_protocol");
}
