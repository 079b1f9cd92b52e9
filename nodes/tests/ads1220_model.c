/* SPI1 + ADS1220 model: see ads1220_model.h. */
#include "ads1220_model.h"

#include <string.h>

#include "stm32f405_regs.h"

#define RESET_SETTLE_US 54u

enum ads_phase { IDLE, WRITING, READING_REGS, READING_DATA };

typedef struct converter {
    bool present, converting, reset_seen, cs_low;
    uint64_t reset_at_us;
    uint8_t regs[4];
    enum ads_phase phase;
    uint32_t reg, left;
    uint32_t data; /* newest conversion, 24 bits */
    uint32_t data_byte;
    uint32_t early, resets, starts;
} converter;

/* chip 0: CS PA4 (the oarlock's, the stretcher's first); chip 1: CS PB0 (the stretcher's second) */
static const uint32_t cs_gpio[ADS1220_MODEL_CHIPS] = {GPIOA_BASE, GPIOB_BASE};
static const uint32_t cs_pin[ADS1220_MODEL_CHIPS] = {4u, 0u};

static struct {
    uint32_t cr1, cr2, sr, dr_in, rcc_apb2enr, rcc_ahb1enr, gpioa_moder;
    /* ADC1 (the oarlock's sweep potentiometer) */
    uint32_t adc_sr, adc_dr, adc_cr2, adc_smpr2, adc_sqr3, adc_ccr;
    bool adc_present;
    uint16_t adc_value;
    uint32_t adc_conversions;
    bool stalled;
    bool dr_read; /* a DR read since OVR was set: the next SR read clears OVR */
    uint32_t illegal;
    uint64_t now_us;
    converter chip[ADS1220_MODEL_CHIPS];
} m;

void ads1220_model_reset_chips(bool present0, bool present1)
{
    memset(&m, 0, sizeof m);
    m.chip[0].present = present0;
    m.chip[1].present = present1;
}
void ads1220_model_reset(bool present) { ads1220_model_reset_chips(present, false); }

void ads1220_model_set_time(uint64_t now_us) { m.now_us = now_us; }
void ads1220_model_set_sweep(bool present, uint16_t value12)
{
    m.adc_present = present;
    m.adc_value = value12;
}
uint32_t ads1220_model_sweep_conversions(void) { return m.adc_conversions; }
void ads1220_model_stall(bool stalled) { m.stalled = stalled; }
const uint8_t *ads1220_model_registers_of(unsigned chip) { return m.chip[chip].regs; }
const uint8_t *ads1220_model_registers(void) { return m.chip[0].regs; }
bool ads1220_model_converting(void) { return m.chip[0].converting; }
uint32_t ads1220_model_illegal(void) { return m.illegal; }
uint32_t ads1220_model_early_commands(void) { return m.chip[0].early + m.chip[1].early; }
uint32_t ads1220_model_resets(void) { return m.chip[0].resets; }
uint32_t ads1220_model_starts(unsigned chip) { return m.chip[chip].starts; }
uint32_t ads1220_model_cr1(void) { return m.cr1; }

bool ads1220_model_convert_on(unsigned chip, int32_t code)
{
    converter *c = &m.chip[chip];
    if (!c->present || !c->converting) {
        return false;
    }
    c->data = (uint32_t)code & 0xFFFFFFu;
    return true;
}
bool ads1220_model_convert(int32_t code) { return ads1220_model_convert_on(0u, code); }

/* One byte into the converter (DIN); the byte it shifts out (DOUT). */
static uint8_t ads_byte(converter *c, uint8_t in)
{
    if (!c->present) {
        return 0xFFu;
    }
    switch (c->phase) {
    case WRITING:
        c->regs[c->reg++ & 3u] = in;
        if (--c->left == 0u) {
            c->phase = IDLE;
        }
        return 0xFFu;
    case READING_REGS: {
        uint8_t out = c->regs[c->reg++ & 3u];
        if (--c->left == 0u) {
            c->phase = IDLE;
        }
        return out;
    }
    case READING_DATA: {
        uint8_t out = (uint8_t)(c->data >> (8u * (2u - c->data_byte)));
        if (++c->data_byte == 3u) {
            c->phase = IDLE;
        }
        return out;
    }
    case IDLE:
    default:
        break;
    }
    if (c->reset_seen && ((m.now_us - c->reset_at_us) < RESET_SETTLE_US)) {
        c->early++;
    }
    if (in == 0x06u) { /* RESET */
        memset(c->regs, 0, sizeof c->regs);
        c->converting = false;
        c->reset_seen = true;
        c->reset_at_us = m.now_us;
        c->resets++;
    } else if (in == 0x08u) { /* START/SYNC */
        c->converting = true;
        c->starts++;
    } else if (in == 0x02u) { /* POWERDOWN */
        c->converting = false;
    } else if ((in & 0xFEu) == 0x10u) { /* RDATA */
        c->phase = READING_DATA;
        c->data_byte = 0;
    } else if ((in & 0xF0u) == 0x20u) { /* RREG */
        c->phase = READING_REGS;
        c->reg = (in >> 2) & 3u;
        c->left = (in & 3u) + 1u;
    } else if ((in & 0xF0u) == 0x40u) { /* WREG */
        c->phase = WRITING;
        c->reg = (in >> 2) & 3u;
        c->left = (in & 3u) + 1u;
    }
    return 0xFFu;
}

uint32_t reg_model_read(uint32_t address);
void reg_model_write(uint32_t address, uint32_t value);

static bool adc_read(uint32_t address, uint32_t *value)
{
    if (address == RCC_AHB1ENR) {
        *value = m.rcc_ahb1enr;
    } else if (address == GPIO_MODER(GPIOA_BASE)) {
        *value = m.gpioa_moder;
    } else if (address == ADC_SR) {
        *value = m.adc_sr;
    } else if (address == ADC_DR) {
        *value = m.adc_dr;
        m.adc_sr &= ~ADC_SR_EOC; /* a DR read clears EOC */
    } else if (address == ADC_CR2) {
        *value = m.adc_cr2;
    } else {
        return false;
    }
    return true;
}

static bool adc_write(uint32_t address, uint32_t value)
{
    if (address == RCC_AHB1ENR) {
        m.rcc_ahb1enr = value;
    } else if (address == GPIO_MODER(GPIOA_BASE)) {
        m.gpioa_moder = value;
    } else if (address == ADC_CCR) {
        m.adc_ccr = value;
    } else if ((address == ADC_CR1) || (address == ADC_SQR1)) {
        if (value != 0u) {
            m.illegal++; /* 12 bits, one conversion */
        }
    } else if (address == ADC_SMPR2) {
        m.adc_smpr2 = value;
    } else if (address == ADC_SQR3) {
        m.adc_sqr3 = value;
    } else if (address == ADC_SR) {
        m.adc_sr &= value; /* rc_w0 */
    } else if (address == ADC_CR2) {
        m.adc_cr2 = value & ~ADC_CR2_SWSTART;
        bool on = (value & ADC_CR2_ADON) != 0u;
        bool channel1 = ((m.gpioa_moder >> 2) & 3u) == GPIO_MODE_ANALOG && (m.adc_sqr3 == 1u);
        if (((value & ADC_CR2_SWSTART) != 0u) && on && channel1 && m.adc_present) {
            uint32_t v = m.adc_value & 0xFFFu;
            m.adc_dr = ((value & ADC_CR2_ALIGN_LEFT) != 0u) ? (v << 4) : v;
            m.adc_sr |= ADC_SR_EOC;
            m.adc_conversions++;
        }
    } else {
        return false;
    }
    return true;
}

uint32_t reg_model_read(uint32_t address)
{
    uint32_t adc_value = 0;
    if (adc_read(address, &adc_value)) {
        return adc_value;
    }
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
    if (adc_write(address, value)) {
        return;
    }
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
        unsigned selected = 0;
        converter *target = NULL;
        for (unsigned i = 0; i < ADS1220_MODEL_CHIPS; i++) {
            if (m.chip[i].cs_low) {
                selected++;
                target = &m.chip[i];
            }
        }
        if (selected > 1u) {
            m.illegal++; /* two converters driving MISO */
        }
        m.dr_in = ((selected == 1u) && mode1) ? ads_byte(target, (uint8_t)value) : 0xFFu;
        m.sr |= SPI_SR_RXNE;
    } else if ((address == GPIO_BSRR(GPIOA_BASE)) || (address == GPIO_BSRR(GPIOB_BASE))) {
        bool known = false;
        for (unsigned i = 0; i < ADS1220_MODEL_CHIPS; i++) {
            if (address != GPIO_BSRR(cs_gpio[i])) {
                continue;
            }
            converter *c = &m.chip[i];
            if ((value & BIT(16u + cs_pin[i])) != 0u) {
                c->cs_low = true;
                known = true;
            }
            if ((value & BIT(cs_pin[i])) != 0u) { /* set wins over reset (RM0090 8.4.7) */
                c->cs_low = false;
                c->phase = IDLE; /* a command ends with the chip select */
                known = true;
            }
        }
        if (!known) {
            m.illegal++;
        }
    } else {
        m.illegal++;
    }
}
