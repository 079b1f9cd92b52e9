/*
 * The oarlock's and stretcher's bridge input path of the board images
 * (ports/stm32f405/bridge_input.c over ads1220.c) against the register model
 * of SPI1 and two ADS1220 (ads1220_model.c), through the apps' descriptors
 * (core/co_app.h) on a fake port: conversions queued in the DRDY interrupt,
 * a SYNC takes every code since the previous one (the oarlock's channel gets
 * all of them, the newest is its bridge code), the stretcher's two
 * converters cycle their multiplexers over ch1-3 and ch4-6; no code since
 * the previous SYNC is sensor_absent; the oarlock's sweep potentiometer on
 * ADC1 converted at the SYNC (sweep_absent when it gives nothing); codes lost (queue full, more than the
 * app takes, a SYNC latched over an untaken one) are counted and raise EMCY
 * 0xFF00 with the count, cleared by the next SYNC without loss.
 */
#include <string.h>

#include "ads1220.h"
#include "ads1220_model.h"
#include "bridge_input.h"
#include "co_app.h"
#include "fake_port.h"
#include "oarlock_app.h"
#include "stm32f405_regs.h"
#include "stretcher_app.h"
#include "test.h"

#define APB2_HZ 84000000u

static uint64_t clock_us;
static co_time_us fake_now(void)
{
    clock_us += 1u;
    ads1220_model_set_time(clock_us);
    return clock_us;
}

static const uint8_t OARLOCK_CONFIG[4] = {ADS1220_MUX_AIN0_AIN1 | ADS1220_GAIN_128,
                                          ADS1220_DR_1000 | ADS1220_CM_CONTINUOUS, ADS1220_VREF_REFP0, 0x00u};
static const uint8_t STRETCHER_MUX[3] = {ADS1220_MUX_AIN0_AIN3 | ADS1220_GAIN_128, ADS1220_MUX_AIN1_AIN3 | ADS1220_GAIN_128,
                                         ADS1220_MUX_AIN2_AIN3 | ADS1220_GAIN_128};

static ads1220 adc[2];
static bridge_input input;
static sweep_adc sweep;
static fake_port port;

static void receive(co_node *node, uint16_t id, uint8_t length, const uint8_t *data)
{
    co_frame frame = make_frame(id, length, data);
    CHECK_EQ(co_node_receive(node, &frame, clock_us), CO_OK);
}

static void start(co_node *node, uint8_t node_id)
{
    const uint8_t nmt[2] = {0x01u, node_id};
    receive(node, 0x000u, 2u, nmt);
}

static void sync_frame(co_node *node)
{
    bridge_input_latch(&input); /* what the board's CAN receive interrupt does at the SYNC */
    receive(node, 0x080u, 0u, NULL);
    uint32_t next_us = 0;
    clock_us += 10000u;
    co_node_process(node, 10000u, &next_us); /* sends the EMCY queued at the SYNC (inhibit time 0) */
}

/* EMCY frames (0x80 + node id) sent since the port was cleared; the last one's code and info. */
static int emcy_count(uint8_t node_id, uint16_t *code, uint32_t *info)
{
    int count = 0;
    for (int i = 0; i < port.count; i++) {
        const co_frame *f = &port.sent[i];
        if (f->id == 0x080u + node_id) {
            count++;
            *code = (uint16_t)(f->data[0] | (f->data[1] << 8));
            *info = (uint32_t)f->data[3] | ((uint32_t)f->data[4] << 8) | ((uint32_t)f->data[5] << 16) |
                    ((uint32_t)f->data[6] << 24);
        }
    }
    return count;
}

static void convert(unsigned chip, int32_t code)
{
    CHECK(ads1220_model_convert_on(chip, code));
    ads1220_drdy_isr(&adc[chip]);
}

static void test_oarlock(void)
{
    ads1220_model_reset(true);
    CHECK_EQ(ads1220_init(&adc[0], SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, OARLOCK_CONFIG, fake_now), 0);
    ads1220 *chips[1] = {&adc[0]};
    const bool present[1] = {true};
    CHECK_EQ(bridge_input_init(&input, chips, present, 1u, 1u), 0);
    co_app_source source = bridge_input_source(&input);
    CHECK(source.codes != NULL);
    memset(&port, 0, sizeof port);
    co_port p = fake_port_interface(&port);
    CHECK_EQ(co_app_oarlock.init(0, &p, &source, 0x30u), CO_OK);
    co_node *node = co_app_oarlock.node(0);
    const oarlock_app *app = (const oarlock_app *)(const void *)node; /* node is the app's first member */
    input.node = node;
    sweep_adc_init(&sweep);
    input.sweep = &sweep;
    ads1220_model_set_sweep(true, 0x900u); /* 16-bit code 36864: (36864 - 32768) x 300/65536 = 18.75 deg */
    od_oarlock.ram.oarlock_configuration.adc_samples_per_sync = 10u; /* 1000 samples/s at a 100 Hz SYNC */
    start(node, 0x30u);

    /* ten conversions, then the SYNC: the channel takes all ten, the newest is the sample's code */
    for (int32_t i = 0; i < 10; i++) {
        convert(0u, 20000 + i);
    }
    fake_port_clear(&port);
    sync_frame(node);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.bridge_code, 20009);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.status & OARLOCK_SENSOR_ABSENT, 0u);
    CHECK_EQ(adc[0].head - adc[0].tail, 0u); /* the queue was emptied at the SYNC */
    CHECK_EQ(input.samples, 1u);
    CHECK_EQ(input.overrun_samples, 0u);
    uint16_t code = 0;
    uint32_t info = 0;
    CHECK_EQ(emcy_count(0x30u, &code, &info), 0);
    /* the sweep potentiometer, converted at the SYNC */
    CHECK_EQ(od_oarlock.ram.oarlock_sample.status & OARLOCK_SWEEP_ABSENT, 0u);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.sweep_angle, 1875);
    CHECK_EQ(ads1220_model_sweep_conversions(), 1u);
    ads1220_model_set_sweep(false, 0u); /* the pot's ADC gives nothing: sweep_absent, counted, no hang */
    convert(0u, 5);
    sync_frame(node);
    CHECK((od_oarlock.ram.oarlock_sample.status & OARLOCK_SWEEP_ABSENT) != 0u);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.status & OARLOCK_SENSOR_ABSENT, 0u);
    CHECK_EQ(sweep.missed, 1u);
    ads1220_model_set_sweep(true, 0x800u);

    /* a conversion after the SYNC's latch belongs to the next SYNC */
    convert(0u, 777);
    bridge_input_latch(&input);
    convert(0u, 888);
    receive(node, 0x080u, 0u, NULL);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.bridge_code, 777);
    CHECK_EQ(app->last.bridge_code, 777);
    sync_frame(node);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.bridge_code, 888);

    /* no conversion since the previous SYNC: sensor_absent */
    sync_frame(node);
    CHECK((od_oarlock.ram.oarlock_sample.status & OARLOCK_SENSOR_ABSENT) != 0u);
    CHECK_EQ(input.absent_samples, 1u);
    CHECK_EQ(input.samples, 5u);

    /* 70 conversions without a SYNC: 6 dropped by the full queue, 32 more than the app takes: 38 lost,
     * counted and raised as EMCY 0xFF00 with the count; the sample is still the newest code */
    for (int32_t i = 0; i < 70; i++) {
        convert(0u, 30000 + i);
    }
    fake_port_clear(&port);
    sync_frame(node);
    CHECK_EQ(adc[0].overruns, 6u + 32u);
    CHECK_EQ(input.codes_dropped, 38u);
    CHECK_EQ(input.overrun_samples, 1u);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.bridge_code, 30063); /* the 64 queued end at 30063 */
    CHECK_EQ(app->last.bridge_code, 30063);
    CHECK_EQ(emcy_count(0x30u, &code, &info), 1);
    CHECK_EQ(code, CO_APP_EMCY_CODE_INPUT_OVERRUN);
    CHECK_EQ(info, 38u);
    CHECK((od_oarlock.ram.comm.error_register & 0x80u) != 0u); /* manufacturer-specific error */

    /* the next SYNC without loss clears it */
    fake_port_clear(&port);
    for (int32_t i = 0; i < 10; i++) {
        convert(0u, 100 + i);
    }
    sync_frame(node);
    CHECK_EQ(emcy_count(0x30u, &code, &info), 1);
    CHECK_EQ(code, 0x0000u);
    CHECK_EQ(input.overrun_samples, 1u);

    /* two SYNC latches before the app took the first (its codes replaced): lost and flagged */
    for (int32_t i = 0; i < 5; i++) {
        convert(0u, 200 + i);
    }
    bridge_input_latch(&input);
    convert(0u, 300);
    fake_port_clear(&port);
    sync_frame(node);
    CHECK_EQ(od_oarlock.ram.oarlock_sample.bridge_code, 300);
    CHECK_EQ(input.codes_dropped, 38u + 5u);
    CHECK_EQ(emcy_count(0x30u, &code, &info), 1);
    CHECK_EQ(code, CO_APP_EMCY_CODE_INPUT_OVERRUN);
    CHECK_EQ(info, 5u);
    CHECK_EQ(ads1220_model_illegal(), 0u);
}

/* The stretcher's converter `chip` completes a conversion of the input its multiplexer selects now. */
static void convert_stretcher(unsigned chip, int32_t base)
{
    uint8_t mux = ads1220_model_registers_of(chip)[0];
    unsigned index = 0;
    for (unsigned i = 0; i < 3u; i++) {
        if (mux == STRETCHER_MUX[i]) {
            index = i;
        }
    }
    convert(chip, base + (int32_t)(chip * 3u + index) * 1000);
}

static void test_stretcher(bool second_present)
{
    ads1220_model_reset_chips(true, second_present);
    bool present[2] = {false, false};
    present[0] = ads1220_init(&adc[0], SPI1_BASE, APB2_HZ, GPIOA_BASE, 4u, OARLOCK_CONFIG, fake_now) == 0;
    present[1] = ads1220_init(&adc[1], SPI1_BASE, APB2_HZ, GPIOB_BASE, 0u, OARLOCK_CONFIG, fake_now) == 0;
    CHECK(present[0]);
    CHECK_EQ(present[1], second_present);
    for (unsigned k = 0; k < 2u; k++) {
        if (present[k]) {
            CHECK_EQ(ads1220_sequence(&adc[k], STRETCHER_MUX, 3u), 0);
            CHECK_EQ(ads1220_model_registers_of(k)[0], STRETCHER_MUX[0]);
        }
    }
    ads1220 *chips[2] = {&adc[0], &adc[1]};
    CHECK_EQ(bridge_input_init(&input, chips, present, 2u, 3u), 0);
    co_app_source source = bridge_input_source(&input);
    CHECK(source.codes == NULL);
    memset(&port, 0, sizeof port);
    co_port p = fake_port_interface(&port);
    CHECK_EQ(co_app_stretcher.init(0, &p, &source, 0x50u), CO_OK);
    co_node *node = co_app_stretcher.node(0);
    input.node = node;
    start(node, 0x50u);

    /* seven conversions per converter (two or three of each input) in a 10 ms SYNC period */
    for (int32_t round = 0; round < 7; round++) {
        for (unsigned k = 0; k < 2u; k++) {
            if (present[k]) {
                convert_stretcher(k, 10 * round);
            }
        }
    }
    bridge_input_latch(&input);
    int32_t values[CO_APP_VALUES_MAX] = {0};
    int count = source.next(source.context, values);
    if (second_present) {
        /* per converter: rounds 0..6 converted inputs 0,1,2,0,1,2,0: newest of input 0 in round 6, 1 in 4, 2 in 5 */
        CHECK_EQ(count, 6);
        static const int32_t round_of[3] = {6, 4, 5};
        for (unsigned c = 0; c < 6u; c++) {
            CHECK_EQ(values[c], 10 * round_of[c % 3u] + (int32_t)c * 1000);
        }
        CHECK_EQ(ads1220_model_starts(1u), 1u + 1u + 7u); /* init, sequence, one restart per conversion */
    } else {
        CHECK_EQ(count, 0); /* ch4-6 missing: the record is absent */
    }
    CHECK_EQ(ads1220_model_starts(0u), 1u + 1u + 7u);
    CHECK_EQ(ads1220_model_registers_of(0u)[0], STRETCHER_MUX[7 % 3]);

    /* through the app at SYNC */
    for (int32_t round = 0; round < 7; round++) {
        for (unsigned k = 0; k < 2u; k++) {
            if (present[k]) {
                convert_stretcher(k, 0);
            }
        }
    }
    sync_frame(node);
    /* without ch4-6 the record is absent (the uncalibrated app reports not_calibrated before sensor_absent) */
    CHECK_EQ(input.absent_samples, second_present ? 0u : 2u);
    CHECK_EQ(od_stretcher.ram.stretcher_sample.status & 0x01u, 0u);
    CHECK_EQ(input.overrun_samples, 0u);
    CHECK_EQ(ads1220_model_illegal(), 0u);
}

int main(void)
{
    test_oarlock();
    test_stretcher(true);
    test_stretcher(false);
    return test_result("test_bridge_input");
}
