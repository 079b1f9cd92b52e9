/* Flash store for 0x1010/0x1011: see flash_nv.h. Flash interface registers: RM0090 3.9. */
#include "flash_nv.h"

#include <string.h>

#include "reg_access.h"
#include "stm32f405_regs.h"

typedef struct nv_header {
    uint32_t magic;
    uint32_t sequence;
    uint32_t length;
    uint32_t check; /* ~(magic ^ sequence ^ length) */
} nv_header;

static const uint32_t sector_address[2] = {FLASH_NV_ADDRESS_A, FLASH_NV_ADDRESS_B};
static const uint32_t sector_number[2] = {FLASH_NV_SECTOR_A, FLASH_NV_SECTOR_B};

static bool header_valid(const nv_header *h)
{
    return (h->magic == FLASH_NV_MAGIC) && (h->length == FLASH_NV_SIZE) &&
           (h->check == ~(h->magic ^ h->sequence ^ h->length));
}

void flash_nv_init(flash_nv *nv)
{
    memset(nv->image, 0xFF, sizeof nv->image);
    nv->current = -1;
    nv->sequence = 0;
    for (int i = 0; i < 2; i++) {
        const nv_header *h = (const nv_header *)(uintptr_t)sector_address[i];
        if (header_valid(h) && ((nv->current < 0) || (h->sequence > nv->sequence))) {
            nv->current = i;
            nv->sequence = h->sequence;
        }
    }
    if (nv->current >= 0) {
        memcpy(nv->image, (const uint8_t *)(uintptr_t)(sector_address[nv->current] + sizeof(nv_header)),
               FLASH_NV_SIZE);
    }
}

int flash_nv_read(void *context, uint32_t offset, void *buffer, size_t size)
{
    flash_nv *nv = context;
    if ((offset > FLASH_NV_SIZE) || (size > FLASH_NV_SIZE - offset)) {
        return CO_ERR_NV;
    }
    memcpy(buffer, &nv->image[offset], size);
    return CO_OK;
}

int flash_nv_write(void *context, uint32_t offset, const void *data, size_t size)
{
    flash_nv *nv = context;
    if ((offset > FLASH_NV_SIZE) || (size > FLASH_NV_SIZE - offset)) {
        return CO_ERR_NV;
    }
    memcpy(&nv->image[offset], data, size);
    return CO_OK;
}

static bool flash_wait(void)
{
    for (uint32_t i = 0; i < 50000000u; i++) { /* > 500 ms at 168 MHz */
        if ((REG_RD(FLASH_SR) & FLASH_SR_BSY) == 0u) {
            return (REG_RD(FLASH_SR) & FLASH_SR_ERRORS) == 0u;
        }
    }
    return false;
}

static bool program_words(uint32_t address, const void *bytes, uint32_t count)
{
    REG_WR(FLASH_CR, FLASH_CR_PSIZE_X32 | FLASH_CR_PG);
    for (uint32_t i = 0; i < count; i++) {
        uint32_t word;
        memcpy(&word, (const uint8_t *)bytes + 4u * i, sizeof word);
        REG_WR(address + 4u * i, word);
        if (!flash_wait()) {
            return false;
        }
    }
    REG_WR(FLASH_CR, 0u);
    return true;
}

int flash_nv_flush(void *context)
{
    flash_nv *nv = context;
    int target = (nv->current == 0) ? 1 : 0;
    REG_WR(FLASH_SR, FLASH_SR_EOP | FLASH_SR_ERRORS); /* write 1 clears */
    if ((REG_RD(FLASH_CR) & FLASH_CR_LOCK) != 0u) {
        REG_WR(FLASH_KEYR, FLASH_KEY1);
        REG_WR(FLASH_KEYR, FLASH_KEY2);
    }
    bool ok = flash_wait();
    if (ok) {
        REG_WR(FLASH_CR, FLASH_CR_PSIZE_X32 | FLASH_CR_SER | (sector_number[target] << FLASH_CR_SNB_SHIFT));
        REG_WR(FLASH_CR, REG_RD(FLASH_CR) | FLASH_CR_STRT);
        ok = flash_wait();
    }
    ok = ok && program_words(sector_address[target] + sizeof(nv_header), nv->image, FLASH_NV_SIZE / 4u);
    nv_header h = {.magic = FLASH_NV_MAGIC, .sequence = nv->sequence + 1u, .length = FLASH_NV_SIZE};
    h.check = ~(h.magic ^ h.sequence ^ h.length);
    /* the header last: a flush cut short leaves this sector invalid and the other one the store */
    ok = ok && program_words(sector_address[target], &h, 4u);
    REG_WR(FLASH_CR, FLASH_CR_LOCK);
    if (!ok) {
        return CO_ERR_NV;
    }
    nv->current = target;
    nv->sequence = h.sequence;
    return CO_OK;
}
