/* generated from src/orac/protocol/vectors/seat.json by orac.protocol.generate — do not edit */
#ifndef ORAC_VECTORS_SEAT_H
#define ORAC_VECTORS_SEAT_H

#include "vectors.h"

/* clang-format off */
static const pdo_vector seat_pdo_vectors[] = {
    {"tpdo1 mid-drive", 1u, 8u, {0x07, 0x00, 0x21, 0x10, 0xC4, 0xF9, 0xC4, 0x09}, 5u, {{0x2000u, 1u, 7}, {0x2000u, 2u, 0}, {0x2000u, 3u, 4129}, {0x2000u, 4u, -1596}, {0x2000u, 5u, 2500}}},
    {"tpdo1 extremes", 1u, 8u, {0xF0, 0x0D, 0xFF, 0x7F, 0x00, 0x80, 0x01, 0xC0}, 5u, {{0x2000u, 1u, 240}, {0x2000u, 2u, 13}, {0x2000u, 3u, 32767}, {0x2000u, 4u, -32768}, {0x2000u, 5u, -16383}}},
    {"tpdo2 counts", 2u, 5u, {0x05, 0x87, 0xD6, 0x12, 0xFF}, 2u, {{0x2000u, 1u, 5}, {0x2000u, 6u, -15542649}}},
};
/* clang-format on */

#endif /* ORAC_VECTORS_SEAT_H */
