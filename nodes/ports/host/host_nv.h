/*
 * ORAC host port: non-volatile storage in a file (stub for store/restore,
 * which arrives next milestone; nothing calls it yet). Without a path,
 * reads fail with CO_ERR_NV ("nothing stored") and writes are refused.
 */
#ifndef ORAC_HOST_NV_H
#define ORAC_HOST_NV_H

#include "co_types.h"

typedef struct host_nv {
    const char *path; /* NULL: no storage */
} host_nv;

int host_nv_read(void *context, uint32_t offset, void *buffer, size_t size);
int host_nv_write(void *context, uint32_t offset, const void *data, size_t size);

#endif /* ORAC_HOST_NV_H */
