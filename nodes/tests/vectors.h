/* The shape of the shared test vectors (protocol/vectors/KIND.json, emitted as nodes/tests/generated/vectors_KIND.h). */
#ifndef ORAC_VECTORS_H
#define ORAC_VECTORS_H

#include <stdint.h>

typedef struct vector_value {
    uint16_t index;
    uint8_t sub;
    int64_t raw;
} vector_value;

typedef struct pdo_vector {
    const char *name;
    uint8_t tpdo;
    uint8_t length;
    uint8_t frame[8];
    uint8_t count;
    vector_value values[8];
} pdo_vector;

#endif /* ORAC_VECTORS_H */
