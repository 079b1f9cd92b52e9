/*
 * The oarlock's sweep potentiometer on the MCU's own ADC1 (RM0090 chapter
 * 13), channel 1 on PA1 (analog mode): the wiper of a 10 kOhm pot across the
 * analog 3.3 V, ratiometric to the ADC's reference (VDDA). One conversion is
 * started at the SYNC (in the CAN receive interrupt, SWSTART) and read in the
 * app's SYNC: 480 sampling cycles + 12 at 21 MHz (PCLK2 / 4) = 23 us, long
 * done by then; the wait for it is bounded. The 12-bit result is left-aligned,
 * so the code is 16-bit (the oarlock's sweep LSB default, 300 deg / 65536,
 * and zero code 32768 take it as it is).
 */
#ifndef ORAC_SWEEP_ADC_H
#define ORAC_SWEEP_ADC_H

#include <stdbool.h>
#include <stdint.h>

typedef struct sweep_adc {
    bool started; /* a conversion was started at the SYNC */
    uint32_t conversions;
    uint32_t missed; /* no result in time (counted; the sample is sweep_absent) */
} sweep_adc;

/* Clock ADC1, PA1 analog, channel 1, 480-cycle sampling, left-aligned, on. */
void sweep_adc_init(sweep_adc *adc);
/* At the SYNC: start one conversion. */
void sweep_adc_start(sweep_adc *adc);
/* The conversion started at the SYNC: true with *code (0..65520), false when there is none. */
bool sweep_adc_read(sweep_adc *adc, int32_t *code);

#endif /* ORAC_SWEEP_ADC_H */
