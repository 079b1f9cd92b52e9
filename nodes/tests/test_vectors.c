/*
 * The shared PDO vectors (protocol/vectors/seat.json): the raw values written into the
 * generated dictionary must pack into exactly the vector's frame (the Python side decodes
 * the same frame in tests/conformance/test_vectors.py).
 */
#include <string.h>

#include "fake_port.h"
#include "generated/vectors_seat.h"
#include "seat_app.h"
#include "test.h"

int main(void)
{
    static fake_port port;
    static seat_app app;
    co_port interface = fake_port_interface(&port);
    CHECK_EQ(seat_app_init(&app, &interface, NULL, 0x20), CO_OK);
    const co_od *od = &od_seat_dictionary;
    for (size_t v = 0; v < sizeof seat_pdo_vectors / sizeof seat_pdo_vectors[0]; v++) {
        const pdo_vector *vector = &seat_pdo_vectors[v];
        for (uint8_t i = 0; i < vector->count; i++) {
            const co_od_entry *entry = NULL;
            CHECK_EQ(co_od_find(od, vector->values[i].index, vector->values[i].sub, &entry), CO_OK);
            uint8_t bytes[8];
            for (unsigned b = 0; b < 8u; b++) {
                bytes[b] = (uint8_t)((uint64_t)vector->values[i].raw >> (8u * b));
            }
            CHECK_EQ(co_od_write(od, entry, bytes, entry->size), CO_OK);
        }
        co_frame frame;
        co_tpdo_build(&app.node.tpdo[vector->tpdo - 1u], od, &frame);
        CHECK_EQ(frame.length, vector->length);
        if (memcmp(frame.data, vector->frame, vector->length) != 0) {
            fprintf(stderr, "vector '%s': frame differs\n", vector->name);
            test_failures++;
        }
    }
    return test_result("test_vectors");
}
