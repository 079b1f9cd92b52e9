/*
 * The bxCAN driver (nodes/ports/stm32f405/bxcan.c) against the register-level
 * model of the peripheral (bxcan_model.c): initialisation and bit timing,
 * filter banks, transmit mailboxes and the software queue, receive FIFO and
 * its overrun, error warning/passive, bus-off and recovery.
 */
#include <string.h>

#include "bxcan.h"
#include "bxcan_model.h"
#include "reg_access.h"
#include "stm32f405_regs.h"
#include "test.h"

#define APB1_HZ 42000000u

static co_time_us fake_now = 1000u;
static co_time_us now_us(void) { return fake_now; }

/* a node with id 5: NMT, SYNC, TIME, SDO request, RPDO1-4, one heartbeat consumer */
static const uint16_t node_ids[] = {0x000, 0x080, 0x100, 0x605, 0x205, 0x305, 0x405, 0x505, 0x701};
#define NODE_IDS (sizeof node_ids / sizeof node_ids[0])

static model_bus_frame bus_frame(uint32_t id, uint8_t length, uint8_t first)
{
    model_bus_frame f = {.id = id, .length = length};
    for (unsigned i = 0; i < length; i++) {
        f.data[i] = (uint8_t)(first + i);
    }
    return f;
}

static bxcan can;

static void start(void)
{
    model_reset(CAN1_BASE);
    fake_now = 1000u;
    CHECK_EQ(bxcan_init(&can, CAN1_BASE, APB1_HZ, 1000, node_ids, NODE_IDS, now_us), CO_OK);
}

static void service_interrupts(void)
{
    for (int i = 0; i < 8; i++) {
        bool any = false;
        if (model_irq_rx0()) { bxcan_rx0_isr(&can); any = true; }
        if (model_irq_tx()) { bxcan_tx_isr(&can); any = true; }
        if (model_irq_sce()) { bxcan_sce_isr(&can); any = true; }
        if (!any) return;
    }
}

static void test_init(void)
{
    start();
    CHECK(!model_in_init());
    /* 1 Mbit/s from 42 MHz: BRP 3 (field 2), BS1 11 tq (field 10), BS2 2 tq (field 1), SJW 1 tq */
    CHECK_EQ(reg_model_read(CAN1_BASE + CAN_BTR), (2u << 0) | (10u << 16) | (1u << 20));
    CHECK_EQ(reg_model_read(CAN1_BASE + CAN_MCR) & (CAN_MCR_TXFP | CAN_MCR_ABOM | CAN_MCR_SLEEP), CAN_MCR_TXFP);
    CHECK_EQ(reg_model_read(CAN1_BASE + CAN_FA1R), 0x7u); /* 9 ids: 3 banks of four */
    CHECK_EQ(reg_model_read(CAN1_BASE + CAN_FMR) & CAN_FMR_FINIT, 0u);
    CHECK_EQ(model_illegal_writes(), 0u);
    /* 125 kbit/s: BRP 24 */
    model_reset(CAN1_BASE);
    CHECK_EQ(bxcan_init(&can, CAN1_BASE, APB1_HZ, 125, node_ids, NODE_IDS, now_us), CO_OK);
    CHECK_EQ(reg_model_read(CAN1_BASE + CAN_BTR) & 0x3FFu, 23u);
    /* not reachable with 14 tq from 42 MHz */
    model_reset(CAN1_BASE);
    CHECK_EQ(bxcan_init(&can, CAN1_BASE, APB1_HZ, 800, node_ids, NODE_IDS, now_us), CO_ERR_ARGUMENT);
    /* a controller that never acknowledges: a clear error, not a hang */
    model_reset(CAN1_BASE);
    model_set_stuck(true);
    CHECK_EQ(bxcan_init(&can, CAN1_BASE, APB1_HZ, 1000, node_ids, NODE_IDS, now_us), BXCAN_ERR_TIMEOUT);
    model_set_stuck(false);
}

static void test_filters(void)
{
    start();
    for (size_t i = 0; i < NODE_IDS; i++) {
        model_bus_frame f = bus_frame(node_ids[i], 2, 0);
        CHECK(model_deliver(&f));
        service_interrupts();
    }
    static const uint32_t others[] = {0x001, 0x081, 0x181, 0x585, 0x606, 0x702, 0x7FF, 0x285};
    for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
        model_bus_frame f = bus_frame(others[i], 1, 0);
        CHECK(!model_deliver(&f));
    }
    model_bus_frame extended = {.id = 0x605u << 18, .extended = true, .length = 1};
    CHECK(!model_deliver(&extended)); /* same STID bits, but IDE set */
    model_bus_frame remote = {.id = 0x080, .rtr = true};
    CHECK(!model_deliver(&remote));
    co_frame frame;
    co_time_us t;
    for (size_t i = 0; i < NODE_IDS; i++) {
        CHECK(bxcan_receive(&can, &frame, &t));
        CHECK_EQ(frame.id, node_ids[i]);
    }
    CHECK(!bxcan_receive(&can, &frame, &t));
    /* re-programming while running (a new RPDO COB-ID): the old id goes, the new one comes */
    uint16_t changed[NODE_IDS];
    memcpy(changed, node_ids, sizeof changed);
    changed[4] = 0x222;
    CHECK_EQ(bxcan_set_filters(&can, changed, NODE_IDS), CO_OK);
    model_bus_frame old_rpdo = bus_frame(0x205, 1, 0);
    model_bus_frame new_rpdo = bus_frame(0x222, 1, 0);
    CHECK(!model_deliver(&old_rpdo));
    CHECK(model_deliver(&new_rpdo));
    CHECK_EQ(model_illegal_writes(), 0u);
    /* the whole of CAN1's 14 banks: 56 ids; one more is refused */
    uint16_t many[BXCAN_FILTER_IDS + 1u];
    for (unsigned i = 0; i < BXCAN_FILTER_IDS + 1u; i++) {
        many[i] = (uint16_t)(0x300u + i);
    }
    CHECK_EQ(bxcan_set_filters(&can, many, BXCAN_FILTER_IDS + 1u), CO_ERR_ARGUMENT);
    CHECK_EQ(bxcan_set_filters(&can, many, BXCAN_FILTER_IDS), CO_OK);
    model_bus_frame last = bus_frame(0x300u + BXCAN_FILTER_IDS - 1u, 0, 0);
    model_bus_frame beyond = bus_frame(0x300u + BXCAN_FILTER_IDS, 0, 0);
    CHECK(model_deliver(&last));
    CHECK(!model_deliver(&beyond));
    uint16_t bad = 0x800;
    CHECK_EQ(bxcan_set_filters(&can, &bad, 1), CO_ERR_ARGUMENT);
}

static void test_transmit(void)
{
    start();
    enum { FRAMES = 3 + BXCAN_TX_QUEUE };
    for (unsigned i = 0; i < FRAMES; i++) {
        co_frame frame = {.id = (uint16_t)(0x700u - i), .length = 8}; /* falling ids: order must not follow them */
        frame.data[0] = (uint8_t)i;
        frame.data[7] = (uint8_t)(0xA0u + i);
        CHECK_EQ(bxcan_send(&can, &frame), CO_OK);
    }
    co_frame one_more = {.id = 0x123, .length = 0};
    CHECK_EQ(bxcan_send(&can, &one_more), CO_ERR_TX_FULL);
    CHECK_EQ(can.counters.tx_queue_full, 1u);
    CHECK_EQ(can.counters.tx_frames, 3u); /* three mailboxes, the rest queued */
    while (model_bus_step() > 0u) {
        service_interrupts();
    }
    CHECK_EQ(model_sent_count(), (unsigned)FRAMES);
    for (unsigned i = 0; i < FRAMES && i < model_sent_count(); i++) {
        const model_bus_frame *f = model_sent(i);
        CHECK_EQ(f->id, 0x700u - i);
        CHECK_EQ(f->length, 8u);
        CHECK_EQ(f->data[0], i);
        CHECK_EQ(f->data[7], 0xA0u + i);
        CHECK(!f->extended && !f->rtr);
    }
    CHECK_EQ(can.counters.tx_frames, (unsigned)FRAMES);
    co_frame bad = {.id = 0x800, .length = 1};
    CHECK_EQ(bxcan_send(&can, &bad), CO_ERR_ARGUMENT);
    CHECK_EQ(model_illegal_writes(), 0u);
}

static void test_receive_overrun(void)
{
    start();
    /* four frames before the interrupt runs: the hardware FIFO holds three, FOVR is set */
    for (uint8_t i = 0; i < 4u; i++) {
        model_bus_frame f = bus_frame(0x080, 1, (uint8_t)(10u + i));
        CHECK(model_deliver(&f));
    }
    CHECK_EQ(model_fifo_level(), 3u);
    CHECK(model_irq_rx0());
    fake_now = 5000u;
    bxcan_rx0_isr(&can);
    CHECK_EQ(model_fifo_level(), 0u);
    CHECK(!model_irq_rx0());
    CHECK_EQ(can.counters.rx_fifo_overruns, 1u);
    CHECK_EQ(can.counters.rx_frames, 3u);
    co_frame frame;
    co_time_us t = 0;
    uint8_t expected[3] = {10, 11, 13}; /* RFLM = 0: the newest message overwrote the third */
    for (unsigned i = 0; i < 3u; i++) {
        CHECK(bxcan_receive(&can, &frame, &t));
        CHECK_EQ(frame.data[0], expected[i]);
        CHECK_EQ(t, 5000u); /* latched in the interrupt */
        CHECK_EQ(frame.length, 1u);
    }
    /* the software queue: 32 entries, the 33rd is dropped and counted */
    for (unsigned i = 0; i < BXCAN_RX_QUEUE + 1u; i++) {
        model_bus_frame f = bus_frame(0x605, 8, (uint8_t)i);
        fake_now = 10000u + i;
        CHECK(model_deliver(&f));
        bxcan_rx0_isr(&can);
    }
    CHECK_EQ(can.counters.rx_queue_overruns, 1u);
    for (unsigned i = 0; i < BXCAN_RX_QUEUE; i++) {
        CHECK(bxcan_receive(&can, &frame, &t));
        CHECK_EQ(frame.data[0], i);
        CHECK_EQ(frame.data[7], i + 7u);
        CHECK_EQ(t, 10000u + i);
    }
    CHECK(!bxcan_receive(&can, &frame, &t));
}

static void test_error_states(void)
{
    start();
    uint8_t tec = 0, rec = 0;
    CHECK_EQ(bxcan_error_state(&can, &tec, &rec), BXCAN_ERROR_ACTIVE);
    model_set_error_counters(0, 100);
    CHECK(model_irq_sce());
    service_interrupts();
    CHECK(!model_irq_sce());
    CHECK_EQ(can.counters.error_warning, 1u);
    CHECK_EQ(bxcan_error_state(&can, &tec, &rec), BXCAN_ERROR_WARNING);
    CHECK_EQ(rec, 100u);
    model_set_error_counters(130, 100);
    service_interrupts();
    CHECK_EQ(can.counters.error_passive, 1u);
    CHECK_EQ(bxcan_error_state(&can, &tec, &rec), BXCAN_ERROR_PASSIVE);
    CHECK_EQ(tec, 130u);
    /* an error-passive node still receives */
    model_bus_frame f = bus_frame(0x080, 0, 0);
    CHECK(model_deliver(&f));
    model_set_error_counters(0, 0);
    service_interrupts();
    CHECK_EQ(bxcan_error_state(&can, NULL, NULL), BXCAN_ERROR_ACTIVE);
    CHECK_EQ(can.counters.error_passive, 1u);
}

static void test_bus_off_recovery(void)
{
    start();
    model_set_ack(false); /* alone on the bus, or the transceiver disconnected */
    co_frame frame = {.id = 0x185, .length = 2, .data = {1, 2}};
    CHECK_EQ(bxcan_send(&can, &frame), CO_OK);
    for (int i = 0; i < 40 && !model_bus_off(); i++) {
        (void)model_bus_step();
        service_interrupts();
    }
    CHECK(model_bus_off());
    CHECK_EQ(can.counters.bus_off, 1u);
    CHECK(can.counters.tx_errors > 0u);
    CHECK_EQ(bxcan_error_state(&can, NULL, NULL), BXCAN_BUS_OFF);
    /* nothing is received while bus-off */
    model_bus_frame sync = bus_frame(0x080, 0, 0);
    CHECK(!model_deliver(&sync));
    /* ABOM = 0: the controller waits for software; the driver holds off 100 ms first */
    model_recessive_sequences(200);
    CHECK(model_bus_off());
    bxcan_poll(&can, BXCAN_BUS_OFF_HOLD_US / 2u);
    CHECK_EQ(can.counters.recoveries, 0u);
    bxcan_poll(&can, BXCAN_BUS_OFF_HOLD_US / 2u);
    CHECK_EQ(can.counters.recoveries, 1u);
    CHECK(!model_in_init());
    CHECK(model_bus_off()); /* leaving initialisation starts the wait for 128 x 11 recessive bits */
    model_recessive_sequences(127);
    CHECK(model_bus_off());
    model_recessive_sequences(1);
    CHECK(!model_bus_off());
    bxcan_poll(&can, 1000u);
    CHECK(!can.bus_off);
    CHECK_EQ(bxcan_error_state(&can, NULL, NULL), BXCAN_ERROR_ACTIVE);
    /* back on a bus with a partner: the pending frame goes out */
    model_set_ack(true);
    CHECK_EQ(model_bus_step(), 1u);
    service_interrupts();
    CHECK_EQ(model_sent_count(), 1u);
    CHECK_EQ(model_sent(0)->id, 0x185u);
    CHECK(model_deliver(&sync));
    CHECK_EQ(model_illegal_writes(), 0u);
}

int main(void)
{
    test_init();
    test_filters();
    test_transmit();
    test_receive_overrun();
    test_error_states();
    test_bus_off_recovery();
    return test_result("test_bxcan");
}
