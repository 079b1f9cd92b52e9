/*
 * A register-level model of the STM32F405's I2C1 and I2C3 (RM0090 chapter
 * 27) with an ST LSM303AGR on each (accelerometer slave 0x19, magnetometer
 * 0x1E, data sheet DocID027765), for host unit tests of i2c_master.c and
 * lsm303agr.c. Peripheral: CR1 (PE, START, STOP and SWRST as the hardware
 * takes them: START sets SB, STOP ends the transfer and clears itself,
 * SWRST clears the state), CR2/CCR/TRISE read back, SR1 (SB cleared by an
 * SR1 read then a DR write; ADDR by an SR1 read then an SR2 read; error
 * flags rc_w0), SR2 (MSL, BUSY, TRA), DR. Master receiver as RM0090 27.3.3:
 * a byte goes to DR (RXNE), the next into the shift register (BTF when both
 * are full); each byte is acknowledged per CR1.ACK when it is received, and
 * the slave stops after a NACKed byte; a STOP while the slave still sends
 * (its last byte ACKed) is counted a protocol error. Device: register file,
 * the accelerometer auto-increments only with the sub-address MSB, the
 * magnetometer always; WHO_AM_I 0x33 / 0x40 read-only. Faults: device
 * absent (address NACK), a bus error at the next address, BUSY stuck until
 * SWRST, a peripheral that never sets SB.
 */
#ifndef ORAC_I2C_MODEL_H
#define ORAC_I2C_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#define I2C_MODEL_BUSES 2u /* 0: I2C1, 1: I2C3 */

void i2c_model_reset(void); /* both buses, a sensor present on each */
void i2c_model_set_time(uint64_t now_us);
void i2c_model_present(unsigned bus, bool present);
void i2c_model_set_id(unsigned bus, uint8_t who_am_i_a);
void i2c_model_bus_error(unsigned bus);        /* BERR at the next address byte, BUSY stuck until SWRST */
void i2c_model_stall(unsigned bus, bool stall); /* START never completes */
void i2c_model_set_axes(unsigned bus, const int16_t mag[3], const int16_t acc[3]);
uint8_t i2c_model_register(unsigned bus, uint8_t address, uint8_t reg);
uint32_t i2c_model_reg(unsigned bus, uint32_t offset); /* a peripheral register (CR1 0x00, CCR 0x1C, ...) */
uint32_t i2c_model_illegal(void);         /* accesses the hardware does not allow */
uint32_t i2c_model_protocol_errors(void); /* a read ended without a NACKed last byte */
uint32_t i2c_model_swrst(unsigned bus);
bool i2c_model_busy(unsigned bus);

#endif /* ORAC_I2C_MODEL_H */
