/* ST LSM303AGR over I2C: see lsm303agr.h. */
#include "lsm303agr.h"

#include <stddef.h>
#include <string.h>

static int check(int i2c_result) { return (i2c_result == I2C_OK) ? LSM303AGR_OK : LSM303AGR_ERR_BUS; }

static int identify_and_configure(lsm303agr *sensor)
{
    i2c_bus *bus = sensor->bus;
    uint8_t id = 0;
    int result = check(i2c_read(bus, LSM303AGR_ACC_ADDRESS, LSM303AGR_WHO_AM_I_A, &id, 1u));
    if (result != LSM303AGR_OK) {
        return result;
    }
    if (id != LSM303AGR_WHO_AM_I_A_VALUE) {
        return LSM303AGR_ERR_IDENTITY;
    }
    result = check(i2c_read(bus, LSM303AGR_MAG_ADDRESS, LSM303AGR_WHO_AM_I_M, &id, 1u));
    if (result != LSM303AGR_OK) {
        return result;
    }
    if (id != LSM303AGR_WHO_AM_I_M_VALUE) {
        return LSM303AGR_ERR_IDENTITY;
    }
    const uint8_t reg1 = LSM303AGR_CTRL_REG1_A_VALUE;
    const uint8_t reg4 = LSM303AGR_CTRL_REG4_A_VALUE;
    const uint8_t mag[3] = {LSM303AGR_CFG_REG_A_M_VALUE, LSM303AGR_CFG_REG_B_M_VALUE, LSM303AGR_CFG_REG_C_M_VALUE};
    result = check(i2c_write(bus, LSM303AGR_ACC_ADDRESS, LSM303AGR_CTRL_REG4_A, &reg4, 1u));
    if (result == LSM303AGR_OK) {
        result = check(i2c_write(bus, LSM303AGR_ACC_ADDRESS, LSM303AGR_CTRL_REG1_A, &reg1, 1u));
    }
    if (result == LSM303AGR_OK) {
        result = check(i2c_write(bus, LSM303AGR_MAG_ADDRESS, LSM303AGR_CFG_REG_A_M, mag, 3u));
    }
    if (result != LSM303AGR_OK) {
        return result;
    }
    uint8_t back1 = 0;
    uint8_t back4 = 0;
    uint8_t back_mag[3] = {0};
    result = check(i2c_read(bus, LSM303AGR_ACC_ADDRESS, LSM303AGR_CTRL_REG1_A, &back1, 1u));
    if (result == LSM303AGR_OK) {
        result = check(i2c_read(bus, LSM303AGR_ACC_ADDRESS, LSM303AGR_CTRL_REG4_A, &back4, 1u));
    }
    if (result == LSM303AGR_OK) {
        result = check(i2c_read(bus, LSM303AGR_MAG_ADDRESS, LSM303AGR_CFG_REG_A_M, back_mag, 3u));
    }
    if (result != LSM303AGR_OK) {
        return result;
    }
    if ((back1 != reg1) || (back4 != reg4) || (memcmp(back_mag, mag, sizeof mag) != 0)) {
        return LSM303AGR_ERR_CONFIG;
    }
    return LSM303AGR_OK;
}

int lsm303agr_init(lsm303agr *sensor, i2c_bus *bus)
{
    if ((sensor == NULL) || (bus == NULL)) {
        return LSM303AGR_ERR_BUS;
    }
    sensor->bus = bus;
    sensor->present = false;
    int result = identify_and_configure(sensor);
    sensor->present = result == LSM303AGR_OK;
    return result;
}

static void axes(const uint8_t raw[6], int16_t out[3])
{
    for (unsigned i = 0; i < 3u; i++) {
        out[i] = (int16_t)(uint16_t)((uint16_t)raw[2u * i] | ((uint16_t)raw[2u * i + 1u] << 8));
    }
}

int lsm303agr_read(lsm303agr *sensor, int16_t mag[3], int16_t acc[3])
{
    if (!sensor->present) {
        return LSM303AGR_ERR_BUS;
    }
    uint8_t raw_mag[6] = {0};
    uint8_t raw_acc[6] = {0};
    int result = check(i2c_read(sensor->bus, LSM303AGR_MAG_ADDRESS, LSM303AGR_OUTX_L_REG_M, raw_mag, 6u));
    if (result == LSM303AGR_OK) {
        result = check(i2c_read(sensor->bus, LSM303AGR_ACC_ADDRESS,
                                LSM303AGR_OUT_X_L_A | LSM303AGR_AUTO_INCREMENT, raw_acc, 6u));
    }
    if (result != LSM303AGR_OK) {
        sensor->failures++;
        sensor->present = false; /* probed again by the caller (lsm303agr_init) */
        return result;
    }
    axes(raw_mag, mag);
    axes(raw_acc, acc);
    sensor->reads++;
    return LSM303AGR_OK;
}
