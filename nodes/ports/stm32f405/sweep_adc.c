/* The oarlock's sweep potentiometer on ADC1: see sweep_adc.h. */
#include "sweep_adc.h"

#include "reg_access.h"
#include "stm32f405_regs.h"

#define SPIN_MAX 2000u /* polls of EOC: far above the 23 us conversion, bounded */

void sweep_adc_init(sweep_adc *adc)
{
    adc->started = false;
    adc->conversions = 0;
    adc->missed = 0;
    REG_SET(RCC_AHB1ENR, RCC_AHB1ENR_GPIOAEN);
    REG_SET(RCC_APB2ENR, RCC_APB2ENR_ADC1EN);
    REG_WR(GPIO_MODER(GPIOA_BASE), REG_RD(GPIO_MODER(GPIOA_BASE)) | (GPIO_MODE_ANALOG << (2u * 1u)));
    REG_WR(ADC_CCR, 1u << 16); /* 84 MHz / 4 = 21 MHz, at most 36 MHz */
    REG_WR(ADC_CR1, 0u);       /* 12 bits, no scan */
    REG_WR(ADC_SMPR2, 7u << 3); /* channel 1: 480 cycles (the pot's 2.5 kOhm source) */
    REG_WR(ADC_SQR1, 0u);       /* one conversion */
    REG_WR(ADC_SQR3, 1u);       /* channel 1 */
    REG_WR(ADC_CR2, ADC_CR2_ALIGN_LEFT | ADC_CR2_ADON);
}

void sweep_adc_start(sweep_adc *adc)
{
    (void)REG_RD(ADC_DR); /* a result nobody took: cleared */
    REG_WR(ADC_SR, 0u);    /* EOC and OVR are rc_w0 */
    REG_WR(ADC_CR2, ADC_CR2_ALIGN_LEFT | ADC_CR2_ADON | ADC_CR2_SWSTART);
    adc->started = true;
}

bool sweep_adc_read(sweep_adc *adc, int32_t *code)
{
    if (!adc->started) {
        return false;
    }
    adc->started = false;
    for (uint32_t i = 0; i < SPIN_MAX; i++) {
        if ((REG_RD(ADC_SR) & ADC_SR_EOC) != 0u) {
            *code = (int32_t)(REG_RD(ADC_DR) & 0xFFFFu); /* reading DR clears EOC */
            adc->conversions++;
            return true;
        }
    }
    adc->missed++;
    return false;
}
