/* SPI1 + ADS1220 model: see ads1220_model.h. */
#include "ads1220_model.h"

#include <string.h>

#include "stm32f405_regs.h"

#define CS_PIN 4u
#define RESET_SETTLE_US 54u

enum ads_phase { IDLE, WRITING, READING_REGS, READING_DATA };

static struct {
    uint32_t cr1, cr2, sr, dr_in, rcc_apb2enr;
    bool stalled;
    bool dr_read; /* a DR read since OVR was set: the next SR read clears OVR */
    bool cs_low;
    uint32_t illegal;
    uint64_t now_us;
    /* the converter */
    bool present, converting, reset_seen;
    uint64_t reset_at_us;
    uint8_t regs[4];
    enum ads_phase phase;
    uint32_t reg, left;
    uint32_t data; /* newest conversion, 24 bits */
    uint32_t data_byte;
    uint32_t early, resets;
} m;

void ads1220_model_reset(bool present)
{
    memset(&m, 0, sizeof m);
    m.present = present;
}

void ads1220_model_set_time(uint64_t now_us) { m.now_us = now_us; }
void ads1220_model_stall(bool stalled) { m.stalled = stalled; }
const uint8_t *ads1220_model_registers(void) { return m.regs; }
bool ads1220_model_converting(void) { return m.converting; }
uint32_t ads1220_model_illegal(void) { return m.illegal; }
uint32_t ads1220_model_early_commands(void) { return m.early; }
uint32_t ads1220_model_resets(void) { return m.resets; }
uint32_t ads1220_model_cr1(void) { return m.cr1; }

bool ads1220_model_convert(int32_t code)
{
    if (!m.present || !m.converting) {
        return false;
    }
    m.data = (uint32_t)code & 0xFFFFFFu;
    return true;
}

/* One byte into the converter (DIN); the byte it shifts out (DOUT). */
static uint8_t ads_byte(uint8_t in)
{
    if (!m.present) {
        return 0xFFu;
    }
    switch (m.phase) {
    case WRITING:
        m.regs[m.reg++ & 3u] = in;
        if (--m.left == 0u) {
            m.phase = IDLE;
        }
        return 0xFFu;
    case READING_REGS: {
        uint8_t out = m.regs[m.reg++ & 3u];
        if (--m.left == 0u) {
            m.phase = IDLE;
        }
        return out;
    }
    case READING_DATA: {
        uint8_t out = (uint8_t)(m.data >> (8u * (2u - m.data_byte)));
        if (++m.data_byte == 3u) {
            m.phase = IDLE;
        }
        return out;
    }
    case IDLE:
    default:
        break;
    }
    if (m.reset_seen && ((m.now_us - m.reset_at_us) < RESET_SETTLE_US)) {
        m.early++;
    }
    if (in == 0x06u) { /* RESET */
        memset(m.regs, 0, sizeof m.regs);
        m.converting = false;
        m.reset_seen = true;
        m.reset_at_us = m.now_us;
        m.resets++;
    } else if (in == 0x08u) { /* START/SYNC */
        m.converting = true;
    } else if (in == 0x02u) { /* POWERDOWN */
        m.converting = false;
    } else if ((in & 0xFEu) == 0x10u) { /* RDATA */
        m.phase = READING_DATA;
        m.data_byte = 0;
    } else if ((in & 0xF0u) == 0x20u) { /* RREG */
        m.phase = READING_REGS;
        m.reg = (in >> 2) & 3u;
        m.left = (in & 3u) + 1u;
    } else if ((in & 0xF0u) == 0x40u) { /* WREG */
        m.phase = WRITING;
        m.reg = (in >> 2) & 3u;
        m.left = (in & 3u) + 1u;
    }
    return 0xFFu;
}

uint32_t reg_model_read(uint32_t address);
void reg_model_write(uint32_t address, uint32_t value);

uint32_t reg_model_read(uint32_t address)
{
    if (address == RCC_APB2ENR) {
        return m.rcc_apb2enr;
    }
    if (address == SPI_CR1(SPI1_BASE)) {
        return m.cr1;
    }
    if (address == SPI_CR2(SPI1_BASE)) {
        return m.cr2;
    }
    if (address == SPI_SR(SPI1_BASE)) {
        uint32_t sr = m.sr;
        if (((m.cr1 & SPI_CR1_SPE) != 0u) && !m.stalled) {
            sr |= SPI_SR_TXE;
        }
        if (m.dr_read) {
            m.sr &= ~SPI_SR_OVR;
            m.dr_read = false;
        }
        return sr;
    }
    if (address == SPI_DR(SPI1_BASE)) {
        m.sr &= ~SPI_SR_RXNE;
        m.dr_read = (m.sr & SPI_SR_OVR) != 0u;
        return m.dr_in;
    }
    m.illegal++;
    return 0u;
}

void reg_model_write(uint32_t address, uint32_t value)
{
    if (address == RCC_APB2ENR) {
        m.rcc_apb2enr = value;
    } else if (address == SPI_CR1(SPI1_BASE)) {
        uint32_t locked = SPI_CR1_BR_MASK | SPI_CR1_CPOL | SPI_CR1_CPHA | SPI_CR1_MSTR;
        if (((m.cr1 & SPI_CR1_SPE) != 0u) && (((value ^ m.cr1) & locked) != 0u)) {
            m.illegal++;
        }
        m.cr1 = value;
    } else if (address == SPI_CR2(SPI1_BASE)) {
        m.cr2 = value;
    } else if (address == SPI_DR(SPI1_BASE)) {
        if (((m.cr1 & SPI_CR1_SPE) == 0u) || m.stalled) {
            m.illegal++;
            return;
        }
        if ((m.sr & SPI_SR_RXNE) != 0u) {
            m.sr |= SPI_SR_OVR;
        }
        bool mode1 = (m.cr1 & (SPI_CR1_CPOL | SPI_CR1_CPHA | SPI_CR1_MSTR | SPI_CR1_LSBFIRST | SPI_CR1_DFF)) ==
                     (SPI_CR1_CPHA | SPI_CR1_MSTR);
        m.dr_in = (m.cs_low && mode1) ? ads_byte((uint8_t)value) : 0xFFu;
        m.sr |= SPI_SR_RXNE;
    } else if (address == GPIO_BSRR(GPIOA_BASE)) {
        if ((value & BIT(16u + CS_PIN)) != 0u) {
            m.cs_low = true;
        }
        if ((value & BIT(CS_PIN)) != 0u) { /* set wins over reset (RM0090 8.4.7) */
            m.cs_low = false;
            m.phase = IDLE; /* a command ends with the chip select */
        }
    } else {
        m.illegal++;
    }
}
