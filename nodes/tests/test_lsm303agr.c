/*
 * The attitude sensors' drivers (ports/stm32f405/i2c_master.c, lsm303agr.c,
 * attitude_input.c) against the register model of I2C1/I2C3 with an
 * LSM303AGR on each (i2c_model.c), and through the oarangle's descriptor on
 * a fake port: fast mode set up (CCR, TRISE, FREQ), both identities checked,
 * the configuration written and read back, a burst read of the six axes of
 * each cluster into the app's record; an absent device (address NACK), a
 * wrong identity, a bus error with BUSY stuck and a peripheral that never
 * starts each end in bounded time with the error flags cleared (the stuck
 * bus reset by SWRST), the cluster absent and the sample sensor_absent, and
 * the cluster back after its re-probe; the boat's record (accelerometer
 * and impeller pulses) through its descriptor.
 */
#include <string.h>

#include "attitude_input.h"
#include "board.h"
#include "fake_port.h"
#include "i2c_master.h"
#include "i2c_model.h"
#include "lsm303agr.h"
#include "boat_app.h"
#include "oarangle_app.h"
#include "stm32f405_regs.h"
#include "test.h"

#define APB1_HZ 42000000u

static uint64_t clock_us;
/* the board's 1 MHz timer, which i2c_master reads (board.c is not linked here) */
co_time_us board_now_us(void)
{
    clock_us += 1u; /* every read of the timer is a microsecond later */
    i2c_model_set_time(clock_us);
    return clock_us;
}

static i2c_bus buses[2];

static void setup_buses(void)
{
    i2c_model_reset();
    CHECK_EQ(i2c_init(&buses[0], I2C1_BASE, APB1_HZ), I2C_OK);
    CHECK_EQ(i2c_init(&buses[1], I2C3_BASE, APB1_HZ), I2C_OK);
}

static void test_init_and_read(void)
{
    setup_buses();
    CHECK_EQ(i2c_init(&buses[0], 0x40005800u, APB1_HZ), I2C_ERR_ARGUMENT); /* I2C2: not a sensor bus */
    CHECK_EQ(i2c_init(&buses[0], I2C1_BASE, APB1_HZ), I2C_OK);
    CHECK_EQ(i2c_model_reg(0, 0x04u), 42u);                  /* FREQ: APB1 in MHz */
    CHECK_EQ(i2c_model_reg(0, 0x1Cu), I2C_CCR_FS | 35u);     /* 42 MHz / (3 x 35) = 400 kHz */
    CHECK_EQ(i2c_model_reg(0, 0x20u), 13u);                  /* 300 ns x 42 MHz + 1 */
    CHECK((i2c_model_reg(0, 0x00u) & I2C_CR1_PE) != 0u);

    lsm303agr sensor = {0};
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_OK);
    CHECK(sensor.present);
    CHECK_EQ(i2c_model_register(0, 0x19u, 0x20u), 0x77u);
    CHECK_EQ(i2c_model_register(0, 0x19u, 0x23u), 0x98u);
    CHECK_EQ(i2c_model_register(0, 0x1Eu, 0x60u), 0x8Cu);
    CHECK_EQ(i2c_model_register(0, 0x1Eu, 0x61u), 0x03u);
    CHECK_EQ(i2c_model_register(0, 0x1Eu, 0x62u), 0x10u);

    const int16_t mag[3] = {-1234, 321, 32767};
    const int16_t acc[3] = {-32768, 16, 8192};
    i2c_model_set_axes(0, mag, acc);
    int16_t got_mag[3] = {0};
    int16_t got_acc[3] = {0};
    CHECK_EQ(lsm303agr_read(&sensor, got_mag, got_acc), LSM303AGR_OK);
    for (unsigned i = 0; i < 3u; i++) {
        CHECK_EQ(got_mag[i], mag[i]);
        CHECK_EQ(got_acc[i], acc[i]);
    }
    CHECK(!i2c_model_busy(0));
    CHECK_EQ(i2c_model_protocol_errors(), 0u);
    CHECK_EQ(i2c_model_illegal(), 0u);
    CHECK_EQ(buses[0].counters.nacks + buses[0].counters.bus_errors + buses[0].counters.timeouts, 0u);
}

static void test_faults(void)
{
    setup_buses();
    lsm303agr sensor = {0};
    /* nothing on the bus: the address is NACKed, AF cleared, STOP sent, in bounded time */
    i2c_model_present(0, false);
    uint64_t before = clock_us;
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_ERR_BUS);
    CHECK(!sensor.present);
    CHECK(clock_us - before < 2u * I2C_TIMEOUT_US);
    CHECK_EQ(buses[0].counters.nacks, 1u);
    CHECK_EQ(i2c_model_reg(0, 0x14u) & I2C_SR1_ERRORS, 0u);
    CHECK(!i2c_model_busy(0));

    /* another part answering at the address */
    i2c_model_present(0, true);
    i2c_model_set_id(0, 0x44u);
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_ERR_IDENTITY);
    i2c_model_set_id(0, 0x33u);
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_OK);

    /* unplugged after init: the read fails, the sensor is marked absent */
    int16_t mag[3];
    int16_t acc[3];
    i2c_model_present(0, false);
    CHECK_EQ(lsm303agr_read(&sensor, mag, acc), LSM303AGR_ERR_BUS);
    CHECK(!sensor.present);
    CHECK_EQ(sensor.failures, 1u);
    CHECK_EQ(lsm303agr_read(&sensor, mag, acc), LSM303AGR_ERR_BUS); /* no transfer until probed again */
    i2c_model_present(0, true);

    /* a bus error with BUSY stuck: BERR cleared, the peripheral reset by SWRST, the next transfer works */
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_OK);
    uint32_t swrst = i2c_model_swrst(0);
    i2c_model_bus_error(0);
    before = clock_us;
    CHECK_EQ(lsm303agr_read(&sensor, mag, acc), LSM303AGR_ERR_BUS);
    CHECK(clock_us - before < 3u * I2C_TIMEOUT_US);
    CHECK_EQ(buses[0].counters.bus_errors, 1u);
    CHECK_EQ(buses[0].counters.resets, 1u);
    CHECK_EQ(i2c_model_swrst(0), swrst + 1u);
    CHECK_EQ(i2c_model_reg(0, 0x14u) & I2C_SR1_ERRORS, 0u);
    CHECK(!i2c_model_busy(0));
    CHECK_EQ(i2c_model_reg(0, 0x1Cu), I2C_CCR_FS | 35u); /* set up again after the reset */
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_OK);
    CHECK_EQ(lsm303agr_read(&sensor, mag, acc), LSM303AGR_OK);

    /* a peripheral that never sets SB: a timeout, not a hang */
    i2c_model_stall(0, true);
    before = clock_us;
    CHECK_EQ(lsm303agr_read(&sensor, mag, acc), LSM303AGR_ERR_BUS);
    CHECK(clock_us - before < 3u * I2C_TIMEOUT_US);
    CHECK_EQ(buses[0].counters.timeouts, 1u);
    i2c_model_stall(0, false);
    CHECK_EQ(lsm303agr_init(&sensor, &buses[0]), LSM303AGR_OK);
    CHECK_EQ(i2c_model_protocol_errors(), 0u);
    CHECK_EQ(i2c_model_illegal(), 0u);
}

static void receive(co_node *node, uint16_t id, uint8_t length, const uint8_t *data)
{
    co_frame frame = make_frame(id, length, data);
    CHECK_EQ(co_node_receive(node, &frame, clock_us), CO_OK);
}

/* The oarangle's two clusters (loom on I2C3 = model bus 1, rigger on I2C1 = bus 0) through its descriptor. */
static void test_oarangle_source(void)
{
    setup_buses();
    static attitude_input input;
    i2c_bus *order[2] = {&buses[1], &buses[0]};
    CHECK_EQ(attitude_input_init(&input, order, 2u), 2);
    const int16_t oar_mag[3] = {100, -200, 300};
    const int16_t oar_acc[3] = {-8192, 0, 4096};
    const int16_t rig_mag[3] = {-10, 20, -30};
    const int16_t rig_acc[3] = {0, 8192, 0};
    i2c_model_set_axes(1, oar_mag, oar_acc);
    i2c_model_set_axes(0, rig_mag, rig_acc);

    static fake_port port;
    co_port p = fake_port_interface(&port);
    co_app_source source = attitude_input_source(&input);
    CHECK_EQ(co_app_oarangle.init(0, &p, &source, 0x40u), CO_OK);
    co_node *node = co_app_oarangle.node(0);
    const uint8_t nmt[2] = {0x01u, 0x40u};
    receive(node, 0x000u, 2u, nmt);
    receive(node, 0x080u, 0u, NULL);
    const struct od_oarangle_raw_sensor_codes *raw = &od_oarangle.ram.raw_sensor_codes;
    CHECK_EQ(raw->raw_loom_magnetometer_x, 100);
    CHECK_EQ(raw->raw_loom_magnetometer_z, 300);
    CHECK_EQ(raw->raw_loom_accelerometer_x, -8192);
    CHECK_EQ(raw->raw_rigger_magnetometer_y, 20);
    CHECK_EQ(raw->raw_rigger_accelerometer_y, 8192);
    CHECK_EQ(od_oarangle.ram.oar_attitude_sample.status & 0x01u, 0u);

    /* the loom cable pulled: NACK, the sample is sensor_absent; plugged back, the re-probe finds it */
    i2c_model_present(1, false);
    receive(node, 0x080u, 0u, NULL);
    CHECK((od_oarangle.ram.oar_attitude_sample.status & 0x01u) != 0u);
    CHECK_EQ(input.absent_samples, 1u);
    CHECK(!input.sensor[0].present);
    CHECK(input.sensor[1].present);
    i2c_model_present(1, true);
    for (unsigned i = 0; i < ATTITUDE_PROBE_SAMPLES; i++) {
        receive(node, 0x080u, 0u, NULL);
    }
    CHECK_EQ(input.probes, 1u);
    CHECK(input.sensor[0].present);
    CHECK_EQ(od_oarangle.ram.oar_attitude_sample.status & 0x01u, 0u);
    CHECK_EQ(input.absent_samples, ATTITUDE_PROBE_SAMPLES); /* until the probe */
    CHECK_EQ(i2c_model_protocol_errors(), 0u);
    CHECK_EQ(i2c_model_illegal(), 0u);
}

/* The boat's record: its one cluster's accelerometer (I2C1) and the impeller pulses latched at SYNC. */
static void test_boat_source(void)
{
    setup_buses();
    static attitude_input input;
    i2c_bus *order[1] = {&buses[0]};
    CHECK_EQ(attitude_input_init(&input, order, 1u), 1);
    static volatile int32_t pulses = 0;
    input.pulses = &pulses;
    const int16_t mag[3] = {1, 2, 3};
    const int16_t acc[3] = {-120, 40, 8190};
    i2c_model_set_axes(0, mag, acc);

    static fake_port port;
    co_port p = fake_port_interface(&port);
    co_app_source source = attitude_input_source(&input);
    CHECK_EQ(co_app_boat.init(0, &p, &source, 0x60u), CO_OK);
    co_node *node = co_app_boat.node(0);
    const uint8_t nmt[2] = {0x01u, 0x60u};
    receive(node, 0x000u, 2u, nmt);
    pulses = 17;
    receive(node, 0x080u, 0u, NULL);
    CHECK_EQ(od_boat.ram.boat_sample.accelerometer_x, -120);
    CHECK_EQ(od_boat.ram.boat_sample.accelerometer_z, 8190);
    CHECK_EQ(od_boat.ram.boat_sample.impeller_pulses, 17);
    CHECK_EQ(od_boat.ram.boat_sample.status & 0x01u, 0u);
    i2c_model_bus_error(0); /* a bus error: the sample is sensor_absent, the bus reset */
    receive(node, 0x080u, 0u, NULL);
    CHECK((od_boat.ram.boat_sample.status & 0x01u) != 0u);
    CHECK_EQ(buses[0].counters.resets, 1u);
    CHECK_EQ(i2c_model_illegal(), 0u);
}

int main(void)
{
    test_init_and_read();
    test_faults();
    test_oarangle_source();
    test_boat_source();
    return test_result("test_lsm303agr");
}
