/*
 * The pulse input-capture driver (nodes/ports/stm32f405/pulse_capture.c)
 * against the register-level timer model (tim_model.c): initialisation at
 * 1 MHz from the APB1 timer clock, edges counted and time-stamped on both
 * channels, the age of the newest edge, overcapture counted and cleared
 * without losing the other channel's flag, an unused channel ignored.
 */
#include "pulse_capture.h"
#include "stm32f405_regs.h"
#include "test.h"
#include "tim_model.h"

#define TIMER_HZ 84000000u /* APB1 timer clock at the board's 168 MHz */
#define TICKS_PER_US (TIMER_HZ / 1000000u)

static pulse_capture pc;

static void service(void)
{
    for (int i = 0; (i < 4) && tim_model_irq(); i++) { /* a driver that leaves a flag set fails below */
        pulse_capture_isr(&pc);
    }
}

static void test_init_and_edges(void)
{
    tim_model_reset(TIM5_BASE);
    CHECK_EQ(pulse_capture_init(&pc, TIM5_BASE, 1234567u, 0x3u), -1);
    CHECK_EQ(pulse_capture_init(&pc, TIM5_BASE, TIMER_HZ, 0x0u), -1);
    CHECK_EQ(pulse_capture_init(&pc, TIM5_BASE, TIMER_HZ, 0x3u), 0);
    CHECK_EQ(tim_model_illegal_writes(), 0u);
    uint32_t edges = 99;
    int32_t age = 0;
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 0u);
    CHECK_EQ(age, -1);

    tim_model_advance(1000u * TICKS_PER_US); /* 1 ms */
    tim_model_edge(1);
    CHECK(tim_model_irq());
    service();
    CHECK(!tim_model_irq());
    tim_model_advance(250u * TICKS_PER_US);
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 1u);
    CHECK_EQ(age, 250);
    pulse_capture_read(&pc, 1, &edges, &age);
    CHECK_EQ(edges, 0u);
    CHECK_EQ(age, -1);

    /* pulses on channel 2, one on channel 1 in between */
    for (int i = 0; i < 5; i++) {
        tim_model_advance(2000u * TICKS_PER_US);
        tim_model_edge(2);
        service();
    }
    tim_model_edge(1);
    service();
    tim_model_advance(10u * TICKS_PER_US);
    pulse_capture_read(&pc, 1, &edges, &age);
    CHECK_EQ(edges, 5u);
    CHECK_EQ(age, 10);
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 2u);
    CHECK_EQ(age, 10);
    CHECK_EQ(pc.channel[0].overcaptures, 0u);
    CHECK_EQ(tim_model_illegal_writes(), 0u);
}

static void test_overcapture(void)
{
    tim_model_reset(TIM5_BASE);
    CHECK_EQ(pulse_capture_init(&pc, TIM5_BASE, TIMER_HZ, 0x3u), 0);
    tim_model_advance(100u * TICKS_PER_US);
    tim_model_edge(1);
    tim_model_advance(100u * TICKS_PER_US);
    tim_model_edge(1); /* before the interrupt ran: CC1OF */
    tim_model_edge(2); /* channel 2's flag must survive the clearing of CC1OF */
    service();
    uint32_t edges = 0;
    int32_t age = 0;
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 2u);
    CHECK_EQ(age, 0); /* the newer capture */
    CHECK_EQ(pc.channel[0].overcaptures, 1u);
    pulse_capture_read(&pc, 1, &edges, &age);
    CHECK_EQ(edges, 1u);
    CHECK(!tim_model_irq());
    /* the next edge is an ordinary one */
    tim_model_advance(50u * TICKS_PER_US);
    tim_model_edge(1);
    service();
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 3u);
    CHECK_EQ(pc.channel[0].overcaptures, 1u);
}

static void test_unused_channel(void)
{
    tim_model_reset(TIM5_BASE);
    CHECK_EQ(pulse_capture_init(&pc, TIM5_BASE, TIMER_HZ, 0x2u), 0); /* channel 2 only */
    tim_model_edge(1);                                                /* CC1E off: no capture */
    CHECK(!tim_model_irq());
    tim_model_edge(2);
    service();
    uint32_t edges = 0;
    int32_t age = 0;
    pulse_capture_read(&pc, 1, &edges, &age);
    CHECK_EQ(edges, 1u);
    pulse_capture_read(&pc, 0, &edges, &age);
    CHECK_EQ(edges, 0u);
    CHECK_EQ(tim_model_illegal_writes(), 0u);
}

int main(void)
{
    test_init_and_edges();
    test_overcapture();
    test_unused_channel();
    return test_result("test_pulse_capture");
}
