/*
 * I2C master on the STM32F405's I2C peripheral (RM0090 chapter 27, the
 * "v1" I2C: SB, ADDR, BTF, RXNE, TXE flags), polled, fast mode 400 kHz:
 * register writes and register reads (a write of the register address,
 * repeated START, the read) of 7-bit devices, as the attitude sensors need.
 *
 * Every wait is bounded by the 1 MHz timer (board_now_us, called directly:
 * an indirect call here would be charged the deepest address-taken function
 * by the stack analysis; I2C_TIMEOUT_US per flag, ~20 bytes at 400 kHz):
 * nothing hangs on a dead or shorted bus. A NACK (AF), a
 * bus error (BERR), lost arbitration (ARLO) or a timeout ends the transfer:
 * the error flags are cleared (rc_w0), a STOP is sent, and when the bus
 * stays busy (a slave holding SDA, the peripheral's BUSY stuck after a
 * glitch) the peripheral is reset (SWRST) and set up again; each case is
 * counted. Reads of 1 and of 3 or more bytes follow RM0090 27.3.3 (the
 * N = 1 and N > 2 methods): ACK cleared before the last byte is received,
 * STOP before it is read.
 */
#ifndef ORAC_I2C_MASTER_H
#define ORAC_I2C_MASTER_H

#include <stdint.h>

#include "co_types.h"

#define I2C_TIMEOUT_US 500u
#define I2C_READ_MAX 32u

enum i2c_result {
    I2C_OK = 0,
    I2C_ERR_ARGUMENT = -1,
    I2C_ERR_NACK = -2,    /* no device answered its address, or it refused a byte */
    I2C_ERR_BUS = -3,     /* bus error or arbitration lost */
    I2C_ERR_TIMEOUT = -4  /* a flag did not come in I2C_TIMEOUT_US */
};

typedef struct i2c_counters {
    uint32_t transfers; /* completed */
    uint32_t nacks, bus_errors, timeouts;
    uint32_t resets; /* SWRST after a bus that stayed busy */
} i2c_counters;

typedef struct i2c_bus {
    uint32_t base;
    uint32_t pclk_hz;
    i2c_counters counters;
} i2c_bus;

/* Clock (I2C1 or I2C3), reset and set up `base` for 400 kHz from the APB1 clock pclk_hz (2-50 MHz, whole
 * MHz). Returns I2C_OK or I2C_ERR_ARGUMENT. */
int i2c_init(i2c_bus *bus, uint32_t base, uint32_t pclk_hz);
/* Write data[0..length) (0..I2C_READ_MAX) to register `reg` of the 7-bit `address`. */
int i2c_write(i2c_bus *bus, uint8_t address, uint8_t reg, const uint8_t *data, uint32_t length);
/* Read `length` bytes (1 or 3..I2C_READ_MAX) from register `reg` on. */
int i2c_read(i2c_bus *bus, uint8_t address, uint8_t reg, uint8_t *data, uint32_t length);

#endif /* ORAC_I2C_MASTER_H */
