/*
 * Robustness under ASan + UBSan on the fake port: malformed and random frames, the right
 * abort code for each protocol error, consistent state afterwards, heartbeat continues.
 * (The vcan variant, UBSan only, is tests/conformance/test_robustness.py.)
 */
#include <string.h>

#include "fake_port.h"
#include "fuzz/fuzz_node.h"
#include "test.h"

#define SDO_RX (0x600u + FUZZ_NODE_ID)
#define SDO_TX (0x580u + FUZZ_NODE_ID)

static co_frame exchange(const uint8_t request[8], uint8_t length)
{
    fake_port_clear(&fuzz_port);
    co_frame frame = make_frame(SDO_RX, length, request);
    CHECK_EQ(co_node_receive(&fuzz_app.node, &frame, 0), CO_OK);
    co_frame response;
    memset(&response, 0, sizeof response);
    if (fuzz_port.count > 0) {
        response = fuzz_port.sent[fuzz_port.count - 1];
    }
    return response;
}

static uint32_t abort_code(const co_frame *response)
{
    if ((response->id != SDO_TX) || (response->data[0] != 0x80u)) {
        return 0;
    }
    return (uint32_t)response->data[4] | ((uint32_t)response->data[5] << 8) | ((uint32_t)response->data[6] << 16) |
           ((uint32_t)response->data[7] << 24);
}

static void test_protocol_errors(void)
{
    fuzz_start();
    /* wrong length: ignored and counted */
    uint32_t malformed = fuzz_app.node.err.rx_malformed;
    co_frame r = exchange((const uint8_t[8]){0x40, 0x18, 0x10, 1}, 4);
    CHECK_EQ(fuzz_port.count, 0);
    CHECK_EQ(fuzz_app.node.err.rx_malformed, malformed + 1u);
    /* unknown command specifier */
    r = exchange((const uint8_t[8]){0xE0, 0x18, 0x10, 1}, 8);
    CHECK_EQ(abort_code(&r), 0x05040001u);
    /* out-of-range subindices: every sub of an existing object beyond its last */
    for (unsigned sub = 10; sub < 256; sub += 7) {
        r = exchange((const uint8_t[8]){0x40, 0x18, 0x10, (uint8_t)sub}, 8);
        CHECK_EQ(abort_code(&r), 0x06090011u);
    }
    /* toggle error in a segmented download */
    r = exchange((const uint8_t[8]){0x21, 0x02, 0x50, 0x00, 128, 0, 0, 0}, 8);
    CHECK_EQ(r.data[0], 0x60);
    r = exchange((const uint8_t[8]){0x10, 1, 2, 3, 4, 5, 6, 7}, 8);
    CHECK_EQ(abort_code(&r), 0x05030000u);
    CHECK(!co_sdo_server_busy(&fuzz_app.node.sdo));
    /* interleaved transfers: a second initiate aborts the first, naming the first object */
    r = exchange((const uint8_t[8]){0x21, 0x02, 0x50, 0x00, 128, 0, 0, 0}, 8);
    r = exchange((const uint8_t[8]){0x40, 0x18, 0x10, 0x01}, 8);
    CHECK_EQ(abort_code(&r), 0x05040001u);
    CHECK_EQ(r.data[1] | (r.data[2] << 8), 0x5002);
    CHECK(!co_sdo_server_busy(&fuzz_app.node.sdo));
    /* block download overrun: more segments than the object holds */
    r = exchange((const uint8_t[8]){0xC2, 0x00, 0x50, 0x01, 1, 0, 0, 0}, 8);
    CHECK_EQ(abort_code(&r), 0);
    r = exchange((const uint8_t[8]){0x01, 9, 9, 9, 9, 9, 9, 9}, 8);
    r = exchange((const uint8_t[8]){0x02, 9, 9, 9, 9, 9, 9, 9}, 8);
    CHECK_EQ(abort_code(&r), 0x06070010u);
    CHECK(!co_sdo_server_busy(&fuzz_app.node.sdo));
    /* timeout: a transfer left open is aborted after 1 s */
    r = exchange((const uint8_t[8]){0x21, 0x02, 0x50, 0x00, 128, 0, 0, 0}, 8);
    fake_port_clear(&fuzz_port);
    uint32_t next = 0;
    co_node_process(&fuzz_app.node, 600000, &next);
    CHECK(next <= 400000u);
    co_node_process(&fuzz_app.node, 400000, &next);
    uint32_t code = 0;
    for (int i = 0; i < fuzz_port.count; i++) {
        code = (fuzz_port.sent[i].id == SDO_TX) ? abort_code(&fuzz_port.sent[i]) : code;
    }
    CHECK_EQ(code, 0x05040000u);
}

static void test_sync_flood_and_heartbeat(void)
{
    fuzz_start();
    unsigned tpdo1 = 0;
    for (unsigned k = 0; k < 20000; k++) {
        fake_port_clear(&fuzz_port);
        uint8_t counter = (uint8_t)(1u + (k % 240u));
        co_frame sync = make_frame(0x080, 1, &counter);
        (void)co_node_receive(&fuzz_app.node, &sync, k * 100u);
        for (int i = 0; i < fuzz_port.count; i++) {
            tpdo1 += (fuzz_port.sent[i].id == 0x1A0u) ? 1u : 0u;
        }
    }
    CHECK_EQ(tpdo1, 20000); /* one TPDO1 per SYNC, none lost, none extra */
    fake_port_clear(&fuzz_port);
    uint32_t next = 0;
    co_node_process(&fuzz_app.node, 1000000, &next);
    CHECK(fuzz_port.count >= 1);
    CHECK_EQ(fuzz_port.sent[0].id, 0x720);
    CHECK_EQ(fuzz_port.sent[0].data[0], 0x05);
}

static void test_random_storm(void)
{
    static uint8_t script[100000];
    uint32_t x = 12345u;
    for (size_t i = 0; i < sizeof script; i++) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        script[i] = (uint8_t)x;
    }
    static const uint16_t ids[] = {0x600u + FUZZ_NODE_ID, 0x200u + FUZZ_NODE_ID, 0x300u + FUZZ_NODE_ID, 0x080u,
                                   0x100u,  0x755u, 0x000u, 0x700u + FUZZ_NODE_ID, 0x7FFu};
    fuzz_run(script, sizeof script, ids, sizeof ids / sizeof ids[0]); /* checks invariants at every step */
    /* afterwards: end any transfer, the node answers and its heartbeat goes on */
    (void)exchange((const uint8_t[8]){0x80, 0, 0, 0}, 8);
    co_frame r = exchange((const uint8_t[8]){0x40, 0x18, 0x10, 0x01}, 8);
    CHECK_EQ(r.id, SDO_TX);
    CHECK_EQ(r.data[0], 0x43);
    fake_port_clear(&fuzz_port);
    co_nmt_state state = co_node_state(&fuzz_app.node);
    uint32_t next = 0;
    co_node_process(&fuzz_app.node, 70000000u, &next); /* longer than any period the storm set */
    co_node_process(&fuzz_app.node, 70000000u, &next);
    bool beat = false;
    for (int i = 0; i < fuzz_port.count; i++) {
        beat = beat || ((fuzz_port.sent[i].id == 0x720u) && (fuzz_port.sent[i].data[0] == (uint8_t)state));
    }
    CHECK(beat || (fuzz_app.node.od->comm->producer_heartbeat_time_ms == 0u));
}

int main(void)
{
    test_protocol_errors();
    test_sync_flood_and_heartbeat();
    test_random_storm();
    return test_result("test_robustness");
}
