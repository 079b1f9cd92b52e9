/*
 * ST LSM303AGR accelerometer + magnetometer (data sheet DocID027765) on I2C
 * (i2c_master.h): one per attitude cluster (hardware/README.md). Two I2C
 * slaves in one package at fixed addresses, so two clusters take two buses.
 *
 * Accelerometer (address 0x19): WHO_AM_I_A (0x0F) = 0x33; CTRL_REG1_A
 * (0x20) = 0x77: 400 Hz, X/Y/Z on; CTRL_REG4_A (0x23) = 0x98: block data
 * update, +-4 g, high resolution (12 bits, left-justified in 16: 0.122
 * mg/code as read, the apps' default LSB 1.1971e-3 m/s^2); OUT_X_L_A (0x28)
 * .. OUT_Z_H_A (0x2D) little-endian, read as one burst (sub-address MSB set:
 * auto-increment).
 * Magnetometer (address 0x1E): WHO_AM_I_M (0x4F) = 0x40; CFG_REG_A_M
 * (0x60) = 0x8C: temperature compensation, 100 Hz, continuous; CFG_REG_B_M
 * (0x61) = 0x03: offset cancellation, low-pass; CFG_REG_C_M (0x62) = 0x10:
 * block data update; OUTX_L_REG_M (0x68) .. OUTZ_H_REG_M (0x6D)
 * little-endian, 1.5 mgauss = 0.15 uT per code (the address increments by
 * itself).
 *
 * Init checks both identities, writes the configuration and reads it back;
 * a cluster that fails any step is absent (the app flags sensor_absent) and
 * is probed again later by its caller. A read is two bursts of 6 bytes
 * (~0.5 ms at 400 kHz); a failed one (NACK, bus error, timeout: i2c_master.h)
 * marks the cluster absent.
 */
#ifndef ORAC_LSM303AGR_H
#define ORAC_LSM303AGR_H

#include <stdbool.h>
#include <stdint.h>

#include "i2c_master.h"

#define LSM303AGR_ACC_ADDRESS 0x19u
#define LSM303AGR_MAG_ADDRESS 0x1Eu
#define LSM303AGR_WHO_AM_I_A 0x0Fu
#define LSM303AGR_WHO_AM_I_A_VALUE 0x33u
#define LSM303AGR_CTRL_REG1_A 0x20u
#define LSM303AGR_CTRL_REG1_A_VALUE 0x77u
#define LSM303AGR_CTRL_REG4_A 0x23u
#define LSM303AGR_CTRL_REG4_A_VALUE 0x98u
#define LSM303AGR_OUT_X_L_A 0x28u
#define LSM303AGR_AUTO_INCREMENT 0x80u /* accelerometer sub-address MSB */
#define LSM303AGR_CFG_REG_A_M 0x60u
#define LSM303AGR_CFG_REG_A_M_VALUE 0x8Cu
#define LSM303AGR_CFG_REG_B_M_VALUE 0x03u
#define LSM303AGR_CFG_REG_C_M_VALUE 0x10u
#define LSM303AGR_WHO_AM_I_M 0x4Fu
#define LSM303AGR_WHO_AM_I_M_VALUE 0x40u
#define LSM303AGR_OUTX_L_REG_M 0x68u

enum lsm303agr_result {
    LSM303AGR_OK = 0,
    LSM303AGR_ERR_BUS = -1,      /* a transfer failed (no answer, bus error, timeout) */
    LSM303AGR_ERR_IDENTITY = -2, /* a device answered with another WHO_AM_I */
    LSM303AGR_ERR_CONFIG = -3    /* the configuration did not read back */
};

typedef struct lsm303agr {
    i2c_bus *bus;
    bool present;   /* identified and configured; false after a failed read */
    uint32_t reads; /* successful */
    uint32_t failures;
} lsm303agr;

/* Identify and configure the sensor on `bus` (set up by i2c_init); the counters are kept across probes (zero
 * the struct once before the first). */
int lsm303agr_init(lsm303agr *sensor, i2c_bus *bus);
/* One sample: magnetometer and accelerometer axes x, y, z as read. */
int lsm303agr_read(lsm303agr *sensor, int16_t mag[3], int16_t acc[3]);

#endif /* ORAC_LSM303AGR_H */
