/*
 * The ADS1220 bridge-ADC driver (nodes/ports/stm32f405/ads1220.c) against the
 * register-level model of SPI1 and the converter (ads1220_model.c): the SPI
 * in mode 1 at 5.25 MHz from the 84 MHz APB2, the configuration written and
 * read back, the wait after RESET, START; an absent converter and a dead SPI
 * refused; conversions sign-extended and taken oldest first; a full queue
 * and a take of fewer than wait counted, the newest kept.
 */
#include "ads1220.h"
#include "ads1220_model.h"
#include "stm32f405_regs.h"
#include "test.h"

#define APB2_HZ 84000000u

uint32_t reg_model_read(uint32_t address);

static uint64_t clock_us;
static co_time_us fake_now(void)
{
    clock_us += 1u; /* every read of the timer is a microsecond later */
    ads1220_model_set_time(clock_us);
    return clock_us;
}

static const uint8_t CONFIG[4] = {ADS1220_MUX_AIN0_AIN1 | ADS1220_GAIN_128, ADS1220_DR_1000 | ADS1220_CM_CONTINUOUS,
                                  ADS1220_VREF_REFP0, 0x00u};
static ads1220 adc;

static void convert(int32_t code)
{
    CHECK(ads1220_model_convert(code));
    ads1220_drdy_isr(&adc);
}

static void test_init(void)
{
    ads1220_model_reset(true);
    clock_us = 0;
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, NULL), -1);
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, fake_now), 0);
    CHECK_EQ(ads1220_model_illegal(), 0u);
    CHECK_EQ(ads1220_model_resets(), 1u);
    CHECK_EQ(ads1220_model_early_commands(), 0u);
    const uint8_t *regs = ads1220_model_registers();
    for (int i = 0; i < 4; i++) {
        CHECK_EQ(regs[i], CONFIG[i]);
    }
    CHECK(ads1220_model_converting());
    uint32_t cr1 = ads1220_model_cr1();
    CHECK_EQ((cr1 & SPI_CR1_BR_MASK) >> SPI_CR1_BR_SHIFT, 3u); /* 84 MHz / 16 = 5.25 MHz <= 6.6 MHz */
    CHECK_EQ(cr1 & (SPI_CR1_CPOL | SPI_CR1_CPHA), SPI_CR1_CPHA);
    CHECK((cr1 & SPI_CR1_SPE) != 0u);
    CHECK((reg_model_read(RCC_APB2ENR) & RCC_APB2ENR_SPI1EN) != 0u);
    CHECK_EQ(adc.spi_errors, 0u);
}

static void test_absent_and_dead(void)
{
    ads1220_model_reset(false); /* nothing on the bus: MISO high */
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, fake_now), -2);
    ads1220_model_reset(true);
    ads1220_model_stall(true);
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, fake_now), -1);
    CHECK(adc.spi_errors > 0u);
    CHECK(!ads1220_model_converting());
}

static void test_conversions(void)
{
    ads1220_model_reset(true);
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, fake_now), 0);
    static const int32_t codes[] = {0, 1, -1, 8388607, -8388608, 123456, -654321};
    for (unsigned i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        convert(codes[i]);
    }
    int32_t got[16] = {0};
    CHECK_EQ(ads1220_take(&adc, got, 16u), 7);
    for (unsigned i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        CHECK_EQ(got[i], codes[i]);
    }
    CHECK_EQ(ads1220_take(&adc, got, 16u), 0);
    CHECK_EQ(adc.conversions, 7u);
    CHECK_EQ(adc.overruns, 0u);
    CHECK_EQ(ads1220_model_illegal(), 0u);
}

static void test_overruns(void)
{
    ads1220_model_reset(true);
    CHECK_EQ(ads1220_init(&adc, SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, CONFIG, fake_now), 0);
    for (int32_t i = 0; i < 70; i++) {
        convert(1000 + i);
    }
    CHECK_EQ(adc.overruns, 6u); /* 64 queued, the last 6 dropped */
    int32_t got[32] = {0};
    CHECK_EQ(ads1220_take(&adc, got, 32u), 32);
    CHECK_EQ(got[0], 1000 + 32); /* the newest 32 of the 64 queued */
    CHECK_EQ(got[31], 1000 + 63);
    CHECK_EQ(adc.overruns, 6u + 32u);
    convert(-5);
    CHECK_EQ(ads1220_take(&adc, got, 32u), 1);
    CHECK_EQ(got[0], -5);
}

int main(void)
{
    test_init();
    test_absent_and_dead();
    test_conversions();
    test_overruns();
    return test_result("test_ads1220");
}
