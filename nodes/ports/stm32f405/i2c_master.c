/* Polled I2C master (RM0090 chapter 27): see i2c_master.h. */
#include "i2c_master.h"

#include <stdbool.h>
#include <stddef.h>

#include "board.h"
#include "reg_access.h"
#include "stm32f405_regs.h"

#define I2C_FAST_HZ 400000u
#define ERROR_FLAGS (I2C_SR1_BERR | I2C_SR1_ARLO | I2C_SR1_AF)

static void setup(const i2c_bus *bus)
{
    uint32_t mhz = bus->pclk_hz / 1000000u;
    REG_WR(I2C_CR1(bus->base), I2C_CR1_SWRST); /* a clean state: the flags and BUSY cleared */
    REG_WR(I2C_CR1(bus->base), 0u);
    REG_WR(I2C_CR2(bus->base), mhz);
    /* fast mode, duty 2:1: f_SCL = f_PCLK / (3 CCR), at or below 400 kHz */
    uint32_t ccr = (bus->pclk_hz + 3u * I2C_FAST_HZ - 1u) / (3u * I2C_FAST_HZ);
    REG_WR(I2C_CCR(bus->base), I2C_CCR_FS | ccr);
    REG_WR(I2C_TRISE(bus->base), (mhz * 300u) / 1000u + 1u); /* 300 ns maximum rise time */
    REG_WR(I2C_CR1(bus->base), I2C_CR1_PE);
}

int i2c_init(i2c_bus *bus, uint32_t base, uint32_t pclk_hz)
{
    if ((bus == NULL) || (pclk_hz < 2000000u) || (pclk_hz > 50000000u) ||
        ((pclk_hz % 1000000u) != 0u) || ((base != I2C1_BASE) && (base != I2C3_BASE))) {
        return I2C_ERR_ARGUMENT;
    }
    bus->base = base;
    bus->pclk_hz = pclk_hz;
    bus->counters = (i2c_counters){0};
    REG_SET(RCC_APB1ENR, (base == I2C1_BASE) ? RCC_APB1ENR_I2C1EN : RCC_APB1ENR_I2C3EN);
    setup(bus);
    return I2C_OK;
}

/* Wait for `flag` in SR1; an error flag ends the wait at once. */
static int wait_sr1(const i2c_bus *bus, uint32_t flag)
{
    co_time_us start = board_now_us();
    for (;;) {
        uint32_t sr1 = REG_RD(I2C_SR1(bus->base));
        if ((sr1 & I2C_SR1_AF) != 0u) {
            return I2C_ERR_NACK;
        }
        if ((sr1 & (I2C_SR1_BERR | I2C_SR1_ARLO)) != 0u) {
            return I2C_ERR_BUS;
        }
        if ((sr1 & flag) != 0u) {
            return I2C_OK;
        }
        if ((board_now_us() - start) > I2C_TIMEOUT_US) {
            return I2C_ERR_TIMEOUT;
        }
    }
}

/* Wait until the hardware has sent the STOP (it clears CR1.STOP) and the bus is free. */
static bool wait_idle(const i2c_bus *bus)
{
    co_time_us start = board_now_us();
    while (((REG_RD(I2C_CR1(bus->base)) & I2C_CR1_STOP) != 0u) ||
           ((REG_RD(I2C_SR2(bus->base)) & I2C_SR2_BUSY) != 0u)) {
        if ((board_now_us() - start) > I2C_TIMEOUT_US) {
            return false;
        }
    }
    return true;
}

/* End a failed transfer: clear the error flags, STOP, and reset the peripheral when the bus stays busy. */
static int fail(i2c_bus *bus, int result)
{
    if (result == I2C_ERR_NACK) {
        bus->counters.nacks++;
    } else if (result == I2C_ERR_BUS) {
        bus->counters.bus_errors++;
    } else {
        bus->counters.timeouts++;
    }
    REG_WR(I2C_SR1(bus->base), 0u); /* BERR, ARLO, AF, OVR, TIMEOUT are rc_w0; the others read-only */
    REG_CLEAR(I2C_CR1(bus->base), I2C_CR1_ACK);
    REG_SET(I2C_CR1(bus->base), I2C_CR1_STOP);
    if (!wait_idle(bus)) {
        bus->counters.resets++;
        setup(bus);
    }
    return result;
}

static void clear_addr(const i2c_bus *bus)
{
    (void)REG_RD(I2C_SR1(bus->base)); /* ADDR clears on SR1 read followed by SR2 read */
    (void)REG_RD(I2C_SR2(bus->base));
}

/* START (or repeated START) and the address byte; ADDR is left set. */
static int address_phase(const i2c_bus *bus, uint8_t address, bool read)
{
    REG_SET(I2C_CR1(bus->base), I2C_CR1_START);
    int result = wait_sr1(bus, I2C_SR1_SB);
    if (result != I2C_OK) {
        return result;
    }
    REG_WR(I2C_DR(bus->base), ((uint32_t)address << 1) | (read ? 1u : 0u)); /* SR1 read + DR write clear SB */
    return wait_sr1(bus, I2C_SR1_ADDR);
}

/* START, address (write) and the register address; the register byte is sent (BTF) when I2C_OK. */
static int begin(i2c_bus *bus, uint8_t address, uint8_t reg)
{
    if (!wait_idle(bus)) {
        bus->counters.resets++;
        setup(bus);
    }
    int result = address_phase(bus, address, false);
    if (result != I2C_OK) {
        return result;
    }
    clear_addr(bus);
    result = wait_sr1(bus, I2C_SR1_TXE);
    if (result != I2C_OK) {
        return result;
    }
    REG_WR(I2C_DR(bus->base), reg);
    return wait_sr1(bus, I2C_SR1_BTF);
}

int i2c_write(i2c_bus *bus, uint8_t address, uint8_t reg, const uint8_t *data, uint32_t length)
{
    if ((bus == NULL) || (address > 0x7Fu) || (length > I2C_READ_MAX) || ((length > 0u) && (data == NULL))) {
        return I2C_ERR_ARGUMENT;
    }
    int result = begin(bus, address, reg);
    for (uint32_t i = 0; (i < length) && (result == I2C_OK); i++) {
        REG_WR(I2C_DR(bus->base), data[i]);
        result = wait_sr1(bus, I2C_SR1_BTF);
    }
    if (result != I2C_OK) {
        return fail(bus, result);
    }
    REG_SET(I2C_CR1(bus->base), I2C_CR1_STOP);
    bus->counters.transfers++;
    return I2C_OK;
}

int i2c_read(i2c_bus *bus, uint8_t address, uint8_t reg, uint8_t *data, uint32_t length)
{
    if ((bus == NULL) || (address > 0x7Fu) || (data == NULL) || (length == 0u) || (length == 2u) ||
        (length > I2C_READ_MAX)) {
        return I2C_ERR_ARGUMENT;
    }
    int result = begin(bus, address, reg);
    if (result == I2C_OK) {
        result = address_phase(bus, address, true); /* repeated START */
    }
    if (result != I2C_OK) {
        return fail(bus, result);
    }
    uint32_t base = bus->base;
    if (length == 1u) { /* N = 1: NACK the only byte, STOP before reading it */
        REG_CLEAR(I2C_CR1(base), I2C_CR1_ACK);
        {
            REG_CRITICAL_ENTER(); /* STOP must follow the ADDR clear before the byte ends (RM0090 27.3.3) */
            clear_addr(bus);
            REG_SET(I2C_CR1(base), I2C_CR1_STOP);
            REG_CRITICAL_EXIT();
        }
        result = wait_sr1(bus, I2C_SR1_RXNE);
        if (result != I2C_OK) {
            return fail(bus, result);
        }
        data[0] = (uint8_t)REG_RD(I2C_DR(base));
    } else { /* N > 2 */
        REG_SET(I2C_CR1(base), I2C_CR1_ACK);
        clear_addr(bus);
        uint32_t i = 0;
        for (; i + 3u < length; i++) {
            result = wait_sr1(bus, I2C_SR1_RXNE);
            if (result != I2C_OK) {
                return fail(bus, result);
            }
            data[i] = (uint8_t)REG_RD(I2C_DR(base));
        }
        /* three left: byte N-2 in DR, N-1 in the shift register; the last is NACKed */
        result = wait_sr1(bus, I2C_SR1_BTF);
        if (result != I2C_OK) {
            return fail(bus, result);
        }
        REG_CLEAR(I2C_CR1(base), I2C_CR1_ACK);
        data[i] = (uint8_t)REG_RD(I2C_DR(base));
        result = wait_sr1(bus, I2C_SR1_BTF);
        if (result != I2C_OK) {
            return fail(bus, result);
        }
        {
            REG_CRITICAL_ENTER(); /* STOP and the read of N-1 together, while the clock is stretched */
            REG_SET(I2C_CR1(base), I2C_CR1_STOP);
            data[i + 1u] = (uint8_t)REG_RD(I2C_DR(base));
            REG_CRITICAL_EXIT();
        }
        result = wait_sr1(bus, I2C_SR1_RXNE);
        if (result != I2C_OK) {
            return fail(bus, result);
        }
        data[i + 2u] = (uint8_t)REG_RD(I2C_DR(base));
    }
    bus->counters.transfers++;
    return I2C_OK;
}
