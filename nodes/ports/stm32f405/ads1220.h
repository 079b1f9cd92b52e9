/*
 * TI ADS1220 24-bit bridge ADC on SPI (the oarlock's and the stretcher's
 * bridge, hardware/README.md: SPI1, CS on PA4, DRDY on PC4). Registers of
 * the SPI from RM0090 chapter 28, commands and configuration registers from
 * the ADS1220 data sheet (SBAS501): SPI mode 1 (CPOL 0, CPHA 1), MSB first,
 * 8-bit frames; commands RESET 0x06, START/SYNC 0x08, POWERDOWN 0x02,
 * RDATA 0x10, RREG 0x20 | rr << 2 | (n - 1), WREG 0x40 | rr << 2 | (n - 1).
 *
 * Init resets the converter, writes its four configuration registers, reads
 * them back (an absent or unpowered ADC answers 0x00 or 0xFF on MISO: init
 * fails and the node reports sensor_absent) and starts continuous conversion.
 * The DRDY falling-edge interrupt reads each conversion (RDATA and three
 * bytes, sign-extended) into a queue; at SYNC the app takes the codes since
 * the previous SYNC, oldest first. A full queue drops the new code and counts
 * it; when more codes wait than the app can take, the oldest are dropped and
 * counted, so the codes taken always end at the SYNC.
 *
 * Polled byte transfers, not DMA: a conversion is four bytes (about 7 us at
 * 5.25 MHz); at 1000 samples/s that is under 1 % of the CPU, and DMA would
 * add a stream and its interrupt for nothing.
 */
#ifndef ORAC_ADS1220_H
#define ORAC_ADS1220_H

#include <stdbool.h>
#include <stdint.h>

#include "co_types.h"

#define ADS1220_QUEUE 64u /* power of two; 64 ms at 1000 samples/s */
#define ADS1220_SEQUENCE_MAX 4u

#define ADS1220_CMD_RESET 0x06u
#define ADS1220_CMD_START 0x08u
#define ADS1220_CMD_POWERDOWN 0x02u
#define ADS1220_CMD_RDATA 0x10u
#define ADS1220_CMD_RREG(reg, n) (0x20u | ((uint32_t)(reg) << 2) | ((uint32_t)(n) - 1u))
#define ADS1220_CMD_WREG(reg, n) (0x40u | ((uint32_t)(reg) << 2) | ((uint32_t)(n) - 1u))

/* Configuration register 0: MUX[7:4] GAIN[3:1] PGA_BYPASS[0]; 1: DR[7:5] MODE[4:3] CM[2] TS[1] BCS[0];
 * 2: VREF[7:6] 50/60[5:4] PSW[3] IDAC[2:0]; 3: I1MUX[7:5] I2MUX[4:2] DRDYM[1]. */
#define ADS1220_MUX_AIN0_AIN1 (0x0u << 4)
#define ADS1220_MUX_AIN2_AVSS (0xAu << 4)
#define ADS1220_MUX_AIN0_AIN3 (0x2u << 4) /* the three half-bridges of a stretcher ADC against the */
#define ADS1220_MUX_AIN1_AIN3 (0x4u << 4) /* completion half-bridge on AIN3 */
#define ADS1220_MUX_AIN2_AIN3 (0x5u << 4)
#define ADS1220_GAIN_128 (0x7u << 1)
#define ADS1220_DR_1000 (0x6u << 5) /* normal mode: 1000 samples/s */
#define ADS1220_CM_CONTINUOUS (1u << 2)
#define ADS1220_VREF_REFP0 (0x1u << 6) /* external reference on REFP0/REFN0: ratiometric */
#define ADS1220_REJECT_50_60 (0x1u << 4) /* simultaneous 50/60 Hz rejection (20 samples/s only) */

typedef struct ads1220 {
    uint32_t spi;     /* SPI peripheral base */
    uint32_t cs_gpio; /* chip select: GPIO port base and pin */
    uint8_t cs_pin;
    uint8_t config[4];
    uint8_t sequence[ADS1220_SEQUENCE_MAX]; /* register 0 values cycled (ads1220_sequence) */
    uint8_t sequence_length;                /* 0 or 1: one input, register 0 from config */
    volatile uint8_t position;              /* the input converting now */
    int32_t queue[ADS1220_QUEUE];
    uint8_t queue_input[ADS1220_QUEUE];     /* each code's index in sequence (0 without one) */
    volatile uint32_t head, tail;
    volatile uint32_t conversions; /* codes read */
    volatile uint32_t overruns;    /* codes dropped: the queue was full, or more waited than were taken */
    volatile uint32_t spi_errors;  /* a transfer that did not complete (no TXE/RXNE, overrun) */
} ads1220;

/* The SPI at f_pclk / 2^(BR + 1), the fastest at or below the ADS1220's 6.6 MHz (SCLK period >= 150 ns);
 * now_us (the 1 MHz timer) times the wait after RESET. Returns 0; -1 for a bad argument or an SPI fault;
 * -2 when the read-back configuration differs (no ADC answering). */
int ads1220_init(ads1220 *adc, uint32_t spi_base, uint32_t pclk_hz, uint32_t cs_gpio, uint8_t cs_pin,
                 const uint8_t config[4], co_time_us (*now_us)(void));
/* Cycle the input multiplexer over `count` (2..ADS1220_SEQUENCE_MAX) register-0 values (MUX | GAIN |
 * PGA_BYPASS), before the DRDY interrupt is enabled: the first is written and conversion restarted (START);
 * after each conversion the interrupt writes the next and restarts, so every code is a whole conversion of
 * one input (the ADS1220's digital filter settles in a single cycle after a restart, SBAS501) and is tagged with
 * its index. Returns 0; -1 for a bad argument or an SPI fault. */
int ads1220_sequence(ads1220 *adc, const uint8_t *reg0, uint8_t count);
/* The DRDY (falling edge) interrupt's body: read the conversion into the queue (and move the multiplexer
 * on when a sequence is set). */
void ads1220_drdy_isr(ads1220 *adc);
/* Move the codes read since the previous take (oldest first, at most `capacity`, the newest ones) into
 * codes; returns how many. */
uint32_t ads1220_take(ads1220 *adc, int32_t *codes, uint32_t capacity);
/* The same with each code's input index into inputs[] (NULL: not wanted). */
uint32_t ads1220_take_tagged(ads1220 *adc, int32_t *codes, uint8_t *inputs, uint32_t capacity);

#endif /* ORAC_ADS1220_H */
