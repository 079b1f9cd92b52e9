/*
 * Fuzz target shared by fuzz_sdo.c and fuzz_pdo.c: the input is a script of frames for one
 * seat node on a fake port. Each 10-byte step is [selector, length, data 0..7]:
 * the selector picks the frame's identifier among the ones that reach the parser under
 * test (or advances time), so a coverage-guided fuzzer spends its time inside SDO or PDO
 * code rather than on identifiers the node ignores. After every step the node's
 * invariants are checked; a violation aborts (the fuzzer reports it as a crash).
 */
#ifndef ORAC_FUZZ_NODE_H
#define ORAC_FUZZ_NODE_H

#include <stdlib.h>
#include <string.h>

#include "../fake_port.h"
#include "seat_app.h"

#define FUZZ_NODE_ID 0x20u

static fake_port fuzz_port;
static seat_app fuzz_app;

static void fuzz_check_invariants(const co_node *node)
{
    const co_sdo_server *sdo = &node->sdo;
    if ((sdo->state > 7u) || (sdo->position > sdo->size + 7u) || (sdo->sequence > 127u)) {
        abort();
    }
    if ((node->emcy.count > CO_EMCY_QUEUE) || (node->od->comm->error_count > CO_ERROR_HISTORY)) {
        abort();
    }
    co_nmt_state state = node->nmt.state;
    if ((state != CO_NMT_PRE_OPERATIONAL) && (state != CO_NMT_OPERATIONAL) && (state != CO_NMT_STOPPED)) {
        abort();
    }
    for (unsigned i = 0; i < CO_PDO_COUNT; i++) {
        if ((node->tpdo[i].map.length > 8u) || (node->rpdo[i].map.length > 8u)) {
            abort();
        }
    }
}

/* A valid RPDO1 (3 loopback values, event-driven) and RPDO2 (synchronous), OPERATIONAL. */
static void fuzz_start(void)
{
    memset(&fuzz_port, 0, sizeof fuzz_port);
    co_port interface = fake_port_interface(&fuzz_port);
    (void)seat_app_init(&fuzz_app, &interface, NULL, FUZZ_NODE_ID);
    co_communication *comm = od_seat_dictionary.comm;
    comm->rpdo_mapping[0].object[0] = 0x50000108u;
    comm->rpdo_mapping[0].object[1] = 0x50000210u;
    comm->rpdo_mapping[0].object[2] = 0x50000320u;
    comm->rpdo_mapping[0].count = 3;
    comm->rpdo_communication[0].cob_id = 0x200u + FUZZ_NODE_ID;
    comm->rpdo_communication[0].transmission_type = 255;
    comm->rpdo_communication[0].event_timer_ms = 5;
    comm->rpdo_mapping[1].object[0] = 0x50000420u; /* 0x5000:4, 32 bits */
    comm->rpdo_mapping[1].count = 1;
    comm->rpdo_communication[1].cob_id = 0x300u + FUZZ_NODE_ID;
    comm->rpdo_communication[1].transmission_type = 1;
    co_frame start = make_frame(0x000, 2, (const uint8_t[]){0x01, FUZZ_NODE_ID});
    (void)co_node_receive(&fuzz_app.node, &start, 0);
}

static void fuzz_run(const uint8_t *data, size_t size, const uint16_t *ids, size_t id_count)
{
    fuzz_start();
    co_time_us now = 0;
    for (size_t at = 0; at + 2u <= size; at += 10u) {
        uint8_t selector = data[at];
        uint8_t length = data[at + 1u] % 9u;
        size_t available = size - at - 2u;
        co_frame frame;
        memset(&frame, 0, sizeof frame);
        frame.length = length;
        memcpy(frame.data, &data[at + 2u], (available < length) ? available : length);
        if (selector >= 0xF0u) { /* time passes */
            uint32_t next = 0;
            uint32_t elapsed = (uint32_t)(selector - 0xF0u) * 150000u;
            co_node_process(&fuzz_app.node, elapsed, &next);
            now += elapsed;
        } else {
            frame.id = ids[selector % id_count];
            if ((frame.id == 0x000u) && (frame.length == 2u) && ((frame.data[0] & 0x80u) != 0u)) {
                frame.data[0] = 0x01; /* no resets: they would hide the state under test */
            }
            (void)co_node_receive(&fuzz_app.node, &frame, now);
        }
        fake_port_clear(&fuzz_port);
        fuzz_check_invariants(&fuzz_app.node);
    }
}

#endif /* ORAC_FUZZ_NODE_H */
