/*
 * A register-level model of the STM32F405's SPI1 (RM0090 chapter 28) with a
 * TI ADS1220 behind it (data sheet SBAS501), for host unit tests of
 * nodes/ports/stm32f405/ads1220.c. SPI: CR1 (BR, CPOL, CPHA and MSTR may
 * change only while SPE = 0, else the write is counted illegal), CR2, SR
 * (TXE set while enabled, a byte completes at once: RXNE set by a DR write,
 * OVR when RXNE was still set), DR (a read clears RXNE). Chip select is PA4
 * through GPIOA BSRR; deselecting ends the converter's command. The ADS1220
 * takes bytes only in SPI mode 1 from an enabled master; it decodes RESET
 * (registers to 0, conversions stopped; a command within 54 us of it is
 * counted early), WREG, RREG, START and RDATA (the newest conversion, MSB
 * first); an absent converter leaves MISO high (0xFF). Two converters:
 * chip 0 selected by PA4, chip 1 by PB0 (the stretcher's second); both
 * selected during a transfer is counted illegal. ADC1 (the oarlock's sweep
 * potentiometer): SWSTART with ADON, PA1 analog and channel 1 selected gives
 * EOC and the 12-bit value in DR (left-aligned with ALIGN); a DR read clears
 * EOC; SR rc_w0. The RCC and GPIOA MODER registers read back what was
 * written.
 */
#ifndef ORAC_ADS1220_MODEL_H
#define ORAC_ADS1220_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#define ADS1220_MODEL_CHIPS 2u

void ads1220_model_reset(bool present); /* chip 0 present or not, chip 1 absent */
void ads1220_model_reset_chips(bool present0, bool present1);
/* The model's clock in microseconds (the test's now_us advances it). */
void ads1220_model_set_time(uint64_t now_us);
/* The sweep potentiometer: present (the ADC converts) and its 12-bit value. */
void ads1220_model_set_sweep(bool present, uint16_t value12);
uint32_t ads1220_model_sweep_conversions(void);
/* A conversion completes with this 24-bit code: DRDY falls (true returned when converting). */
bool ads1220_model_convert(int32_t code);
bool ads1220_model_convert_on(unsigned chip, int32_t code);
const uint8_t *ads1220_model_registers_of(unsigned chip);
uint32_t ads1220_model_starts(unsigned chip); /* START commands taken */
/* Make SPI1 stop completing bytes (TXE never set): a dead peripheral. */
void ads1220_model_stall(bool stalled);
const uint8_t *ads1220_model_registers(void);
bool ads1220_model_converting(void);
uint32_t ads1220_model_illegal(void);       /* register accesses the hardware does not allow */
uint32_t ads1220_model_early_commands(void); /* commands within 54 us of a RESET */
uint32_t ads1220_model_resets(void);
uint32_t ads1220_model_cr1(void);

#endif /* ORAC_ADS1220_MODEL_H */
