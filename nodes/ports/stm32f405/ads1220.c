/* ADS1220 bridge ADC on SPI: see ads1220.h. */
#include "ads1220.h"

#include <string.h>

#include "reg_access.h"
#include "stm32f405_regs.h"

#define SCLK_MAX_HZ 6600000u
#define RESET_WAIT_US 100u
#define SPIN_MAX 10000u /* polls of a flag: far above the 1.5 us of one byte at 5.25 MHz */

static void select_chip(const ads1220 *adc, bool selected)
{
    /* BSRR: the low half sets the pin (high: deselected), the high half resets it (low: selected) */
    REG_WR(GPIO_BSRR(adc->cs_gpio), selected ? BIT(16u + adc->cs_pin) : BIT(adc->cs_pin));
}

static bool wait_flag(const ads1220 *adc, uint32_t flag)
{
    for (uint32_t i = 0; i < SPIN_MAX; i++) {
        if ((REG_RD(SPI_SR(adc->spi)) & flag) != 0u) {
            return true;
        }
    }
    return false;
}

/* One full-duplex byte; false on a fault (counted). */
static bool transfer(ads1220 *adc, uint8_t out, uint8_t *in)
{
    if (!wait_flag(adc, SPI_SR_TXE)) {
        adc->spi_errors = adc->spi_errors + 1u;
        return false;
    }
    REG_WR(SPI_DR(adc->spi), out);
    if (!wait_flag(adc, SPI_SR_RXNE)) {
        adc->spi_errors = adc->spi_errors + 1u;
        return false;
    }
    uint8_t byte = (uint8_t)REG_RD(SPI_DR(adc->spi)); /* reading DR clears RXNE */
    if ((REG_RD(SPI_SR(adc->spi)) & SPI_SR_OVR) != 0u) {
        (void)REG_RD(SPI_DR(adc->spi)); /* OVR clears on a DR read followed by an SR read */
        (void)REG_RD(SPI_SR(adc->spi));
        adc->spi_errors = adc->spi_errors + 1u;
        return false;
    }
    if (in != NULL) {
        *in = byte;
    }
    return true;
}

/* A command and its bytes within one chip select. */
static bool exchange(ads1220 *adc, const uint8_t *out, uint8_t *in, uint32_t length)
{
    bool ok = true;
    select_chip(adc, true);
    for (uint32_t i = 0; (i < length) && ok; i++) {
        ok = transfer(adc, out[i], (in != NULL) ? &in[i] : NULL);
    }
    (void)wait_flag(adc, SPI_SR_TXE);
    select_chip(adc, false);
    return ok;
}

int ads1220_init(ads1220 *adc, uint32_t spi_base, uint32_t pclk_hz, uint32_t cs_gpio, uint8_t cs_pin,
                 const uint8_t config[4], co_time_us (*now_us)(void))
{
    if ((adc == NULL) || (config == NULL) || (now_us == NULL) || (cs_pin > 15u) || (pclk_hz < 2u * 1000000u)) {
        return -1;
    }
    memset(adc, 0, sizeof *adc);
    adc->spi = spi_base;
    adc->cs_gpio = cs_gpio;
    adc->cs_pin = cs_pin;
    memcpy(adc->config, config, sizeof adc->config);
    uint32_t br = 0;
    while ((br < 7u) && ((pclk_hz >> (br + 1u)) > SCLK_MAX_HZ)) {
        br++;
    }
    if ((pclk_hz >> (br + 1u)) > SCLK_MAX_HZ) {
        return -1;
    }
    if (spi_base == SPI1_BASE) {
        REG_SET(RCC_APB2ENR, RCC_APB2ENR_SPI1EN);
    }
    select_chip(adc, false);
    uint32_t cr1 = SPI_CR1_MSTR | SPI_CR1_CPHA | (br << SPI_CR1_BR_SHIFT) | SPI_CR1_SSM | SPI_CR1_SSI;
    uint32_t current = REG_RD(SPI_CR1(spi_base));
    if (current != (cr1 | SPI_CR1_SPE)) { /* a second converter on the same SPI finds it set up */
        if ((current & SPI_CR1_SPE) != 0u) {
            REG_WR(SPI_CR1(spi_base), current & ~SPI_CR1_SPE); /* BR, CPOL, CPHA may change only while SPE = 0 */
        }
        REG_WR(SPI_CR2(spi_base), 0u);
        REG_WR(SPI_CR1(spi_base), cr1); /* mode 1, MSB first, 8 bits, NSS by software held high */
        REG_WR(SPI_CR1(spi_base), cr1 | SPI_CR1_SPE);
    }

    const uint8_t reset[1] = {ADS1220_CMD_RESET};
    const uint8_t write[5] = {(uint8_t)ADS1220_CMD_WREG(0, 4), config[0], config[1], config[2], config[3]};
    const uint8_t read[5] = {(uint8_t)ADS1220_CMD_RREG(0, 4), 0, 0, 0, 0};
    uint8_t back[5] = {0};
    const uint8_t start[1] = {ADS1220_CMD_START};
    if (!exchange(adc, reset, NULL, 1u)) {
        return -1;
    }
    /* after RESET the converter takes 50 us + 32 t_CLK (54 us at its 4.096 MHz clock) before a command */
    co_time_us reset_at = now_us();
    while ((now_us() - reset_at) < RESET_WAIT_US) {
    }
    if (!exchange(adc, write, NULL, 5u) || !exchange(adc, read, back, 5u)) {
        return -1;
    }
    if (memcmp(&back[1], config, 4u) != 0) {
        return -2;
    }
    return exchange(adc, start, NULL, 1u) ? 0 : -1;
}

int ads1220_sequence(ads1220 *adc, const uint8_t *reg0, uint8_t count)
{
    if ((adc == NULL) || (reg0 == NULL) || (count < 2u) || (count > ADS1220_SEQUENCE_MAX)) {
        return -1;
    }
    memcpy(adc->sequence, reg0, count);
    adc->sequence_length = count;
    adc->position = 0;
    adc->config[0] = reg0[0];
    const uint8_t write[2] = {(uint8_t)ADS1220_CMD_WREG(0, 1), reg0[0]};
    const uint8_t start[1] = {ADS1220_CMD_START};
    return (exchange(adc, write, NULL, 2u) && exchange(adc, start, NULL, 1u)) ? 0 : -1;
}

void ads1220_drdy_isr(ads1220 *adc)
{
    const uint8_t rdata[4] = {ADS1220_CMD_RDATA, 0, 0, 0};
    uint8_t in[4] = {0};
    uint8_t input = adc->position;
    bool read = exchange(adc, rdata, in, 4u);
    if (adc->sequence_length > 1u) { /* the next input; a write restarts the conversion, START makes sure */
        adc->position = (uint8_t)((input + 1u) % adc->sequence_length);
        const uint8_t write[2] = {(uint8_t)ADS1220_CMD_WREG(0, 1), adc->sequence[adc->position]};
        const uint8_t start[1] = {ADS1220_CMD_START};
        (void)(exchange(adc, write, NULL, 2u) && exchange(adc, start, NULL, 1u));
    }
    if (!read) {
        return;
    }
    uint32_t raw = ((uint32_t)in[1] << 16) | ((uint32_t)in[2] << 8) | in[3];
    int32_t code = (int32_t)(raw ^ 0x800000u) - 0x800000; /* 24-bit two's complement */
    adc->conversions = adc->conversions + 1u;
    if ((adc->head - adc->tail) >= ADS1220_QUEUE) {
        adc->overruns = adc->overruns + 1u;
        return;
    }
    adc->queue[adc->head & (ADS1220_QUEUE - 1u)] = code;
    adc->queue_input[adc->head & (ADS1220_QUEUE - 1u)] = input;
    adc->head = adc->head + 1u;
}

uint32_t ads1220_take_tagged(ads1220 *adc, int32_t *codes, uint8_t *inputs, uint32_t capacity)
{
    REG_CRITICAL_ENTER();
    uint32_t waiting = adc->head - adc->tail;
    if (waiting > capacity) {
        adc->overruns = adc->overruns + (waiting - capacity); /* keep the newest: they end at this SYNC */
        adc->tail = adc->head - capacity;
        waiting = capacity;
    }
    for (uint32_t i = 0; i < waiting; i++) {
        uint32_t slot = (adc->tail + i) & (ADS1220_QUEUE - 1u);
        codes[i] = adc->queue[slot];
        if (inputs != NULL) {
            inputs[i] = adc->queue_input[slot];
        }
    }
    adc->tail = adc->tail + waiting;
    REG_CRITICAL_EXIT();
    return waiting;
}

uint32_t ads1220_take(ads1220 *adc, int32_t *codes, uint32_t capacity)
{
    return ads1220_take_tagged(adc, codes, NULL, capacity);
}
