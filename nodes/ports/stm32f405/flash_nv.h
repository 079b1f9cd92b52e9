/*
 * Non-volatile storage for 0x1010/0x1011 in two 16 KiB flash sectors of the
 * STM32F405 (sectors 1 and 2, 0x0800 4000 and 0x0800 8000; RM0090 3.3 table 5).
 *
 * The core writes its store image piece by piece (co_storage.c) and then
 * calls nv_flush once: the pieces gather in a RAM copy of FLASH_NV_SIZE
 * bytes, and the flush erases the sector not in use, programs the image and
 * last a header {magic, sequence, length}; at start-up the valid sector with
 * the higher sequence is the store. Power lost during a flush leaves the
 * previous store intact (its sector is not touched).
 * Erasing a 16 KiB sector stalls the CPU (code runs from the same flash)
 * for 250 ms typical, 500 ms max (datasheet, x32): store in PRE-OPERATIONAL.
 */
#ifndef ORAC_FLASH_NV_H
#define ORAC_FLASH_NV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "port.h"

#define FLASH_NV_SIZE 2048u
#define FLASH_NV_SECTOR_A 1u
#define FLASH_NV_SECTOR_B 2u
#define FLASH_NV_ADDRESS_A 0x08004000u
#define FLASH_NV_ADDRESS_B 0x08008000u
#define FLASH_NV_MAGIC 0x564E524Fu /* "ORNV" */

typedef struct flash_nv {
    uint8_t image[FLASH_NV_SIZE];
    uint32_t sequence;
    int current; /* 0: sector A holds the store, 1: B, -1: none */
} flash_nv;

/* Load the newest valid store into RAM (erased bytes read 0xFF when there is none). */
void flash_nv_init(flash_nv *nv);
int flash_nv_read(void *context, uint32_t offset, void *buffer, size_t size);
int flash_nv_write(void *context, uint32_t offset, const void *data, size_t size);
int flash_nv_flush(void *context);

#endif /* ORAC_FLASH_NV_H */
