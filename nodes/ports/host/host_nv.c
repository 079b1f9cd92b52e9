#include "host_nv.h"

#include <stdio.h>

int host_nv_read(void *context, uint32_t offset, void *buffer, size_t size)
{
    const host_nv *nv = context;
    if ((nv == NULL) || (nv->path == NULL)) {
        return CO_ERR_NV;
    }
    FILE *file = fopen(nv->path, "rb");
    if (file == NULL) {
        return CO_ERR_NV;
    }
    int result = ((fseek(file, (long)offset, SEEK_SET) == 0) && (fread(buffer, 1, size, file) == size)) ? CO_OK
                                                                                                       : CO_ERR_NV;
    fclose(file);
    return result;
}

int host_nv_write(void *context, uint32_t offset, const void *data, size_t size)
{
    const host_nv *nv = context;
    if ((nv == NULL) || (nv->path == NULL)) {
        return CO_ERR_NV;
    }
    FILE *file = fopen(nv->path, "r+b");
    if (file == NULL) {
        file = fopen(nv->path, "w+b");
    }
    if (file == NULL) {
        return CO_ERR_NV;
    }
    int result = ((fseek(file, (long)offset, SEEK_SET) == 0) && (fwrite(data, 1, size, file) == size)) ? CO_OK
                                                                                                        : CO_ERR_NV;
    if (fclose(file) != 0) {
        result = CO_ERR_NV;
    }
    return result;
}
