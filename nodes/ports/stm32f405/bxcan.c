/* bxCAN driver: see bxcan.h. Register names and bits: RM0090 32.9 (stm32f405_regs.h). */
#include "bxcan.h"

#include "reg_access.h"
#include "stm32f405_regs.h"

#define R(can, offset) ((can)->base + (offset))

static bool wait_inak(const bxcan *can, bool set)
{
    for (uint32_t i = 0; i < BXCAN_INIT_WAIT; i++) {
        if (((REG_RD(R(can, CAN_MSR)) & CAN_MSR_INAK) != 0u) == set) {
            return true;
        }
    }
    return false;
}

static int bit_timing(uint32_t apb1_hz, uint16_t kbit_s, uint32_t *btr)
{
    const uint32_t quanta = 14u; /* 1 sync + 11 (BS1) + 2 (BS2): sample point 85.7 % */
    if (kbit_s == 0u) {
        return CO_ERR_ARGUMENT;
    }
    uint32_t per_bit = (uint32_t)kbit_s * 1000u * quanta;
    if ((apb1_hz % per_bit) != 0u) {
        return CO_ERR_ARGUMENT;
    }
    uint32_t prescaler = apb1_hz / per_bit;
    if ((prescaler < 1u) || (prescaler > 1024u)) {
        return CO_ERR_ARGUMENT;
    }
    *btr = ((prescaler - 1u) << CAN_BTR_BRP_SHIFT) | ((11u - 1u) << CAN_BTR_TS1_SHIFT) |
           ((2u - 1u) << CAN_BTR_TS2_SHIFT) | (0u << CAN_BTR_SJW_SHIFT);
    return CO_OK;
}

int bxcan_set_filters(bxcan *can, const uint16_t *ids, size_t count)
{
    if ((count > BXCAN_FILTER_IDS) || ((count > 0u) && (ids == NULL))) {
        return CO_ERR_ARGUMENT;
    }
    for (size_t i = 0; i < count; i++) {
        if (ids[i] > 0x7FFu) {
            return CO_ERR_ARGUMENT;
        }
    }
    REG_SET(R(can, CAN_FMR), CAN_FMR_FINIT);
    uint32_t banks = (uint32_t)((count + 3u) / 4u);
    uint32_t active = 0u;
    for (uint32_t bank = 0; bank < CAN1_FILTER_BANKS; bank++) {
        uint32_t words[4];
        for (uint32_t k = 0; k < 4u; k++) {
            size_t index = (size_t)(bank * 4u + k);
            /* unused slots repeat the bank's first id, so they add nothing */
            uint16_t id = (index < count) ? ids[index] : ((bank < banks) ? ids[bank * 4u] : 0u);
            words[k] = (uint32_t)id << CAN_FILTER16_STID_SHIFT; /* IDE = 0, RTR = 0: data frames only */
        }
        if (bank < banks) {
            active |= BIT(bank);
            REG_WR(R(can, CAN_FR1(bank)), words[0] | (words[1] << 16));
            REG_WR(R(can, CAN_FR2(bank)), words[2] | (words[3] << 16));
        }
    }
    uint32_t mask = (1u << CAN1_FILTER_BANKS) - 1u;
    REG_WR(R(can, CAN_FA1R), REG_RD(R(can, CAN_FA1R)) & ~mask); /* deactivate before changing modes */
    REG_WR(R(can, CAN_FM1R), REG_RD(R(can, CAN_FM1R)) | mask);  /* list mode */
    REG_WR(R(can, CAN_FS1R), REG_RD(R(can, CAN_FS1R)) & ~mask); /* 16-bit scale */
    REG_WR(R(can, CAN_FFA1R), REG_RD(R(can, CAN_FFA1R)) & ~mask); /* FIFO 0 */
    REG_WR(R(can, CAN_FA1R), REG_RD(R(can, CAN_FA1R)) | active);
    REG_CLEAR(R(can, CAN_FMR), CAN_FMR_FINIT);
    return CO_OK;
}

int bxcan_init(bxcan *can, uint32_t base, uint32_t apb1_hz, uint16_t kbit_s, const uint16_t *ids, size_t count,
               co_time_us (*now_us)(void))
{
    if ((can == NULL) || (now_us == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    uint32_t btr = 0;
    if (bit_timing(apb1_hz, kbit_s, &btr) != CO_OK) {
        return CO_ERR_ARGUMENT;
    }
    *can = (bxcan){.base = base, .now_us = now_us};
    /* leave sleep, enter initialisation (RM0090 32.4.1) */
    REG_WR(R(can, CAN_MCR), CAN_MCR_INRQ);
    if (!wait_inak(can, true)) {
        return BXCAN_ERR_TIMEOUT;
    }
    /* TXFP: mailboxes leave in request order; ABOM = 0: bus-off recovery is ours; no time-triggered mode */
    REG_WR(R(can, CAN_MCR), CAN_MCR_INRQ | CAN_MCR_TXFP);
    REG_WR(R(can, CAN_BTR), btr);
    int result = bxcan_set_filters(can, ids, count);
    if (result != CO_OK) {
        return result;
    }
    REG_WR(R(can, CAN_IER), CAN_IER_TMEIE | CAN_IER_FMPIE0 | CAN_IER_FOVIE0 | CAN_IER_EWGIE | CAN_IER_EPVIE |
                                CAN_IER_BOFIE | CAN_IER_ERRIE);
    REG_CLEAR(R(can, CAN_MCR), CAN_MCR_INRQ);
    return wait_inak(can, false) ? CO_OK : BXCAN_ERR_TIMEOUT;
}

static void write_mailbox(bxcan *can, uint32_t box, const co_frame *frame)
{
    uint32_t low = 0;
    uint32_t high = 0;
    for (uint32_t i = 0; i < 4u; i++) {
        low |= (uint32_t)frame->data[i] << (8u * i);
        high |= (uint32_t)frame->data[4u + i] << (8u * i);
    }
    REG_WR(R(can, CAN_TDTR(box)), frame->length);
    REG_WR(R(can, CAN_TDLR(box)), low);
    REG_WR(R(can, CAN_TDHR(box)), high);
    /* standard identifier, data frame (CANopen here sends no remote frames) */
    REG_WR(R(can, CAN_TIR(box)), ((uint32_t)frame->id << CAN_RIR_STID_SHIFT) | CAN_TIR_TXRQ);
    can->counters.tx_frames++;
}

/* A free mailbox (TME set), or -1. */
static int free_mailbox(const bxcan *can)
{
    uint32_t tsr = REG_RD(R(can, CAN_TSR));
    for (uint32_t box = 0; box < BXCAN_MAILBOXES; box++) {
        if ((tsr & CAN_TSR_TME(box)) != 0u) {
            return (int)box;
        }
    }
    return -1;
}

/* Move queued frames into free mailboxes (caller holds the critical section or is the TX interrupt). */
static void drain_tx(bxcan *can)
{
    while (can->tx_tail != can->tx_head) {
        int box = free_mailbox(can);
        if (box < 0) {
            return;
        }
        write_mailbox(can, (uint32_t)box, &can->tx[can->tx_tail & (BXCAN_TX_QUEUE - 1u)]);
        can->tx_tail = can->tx_tail + 1u;
    }
}

int bxcan_send(bxcan *can, const co_frame *frame)
{
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->length > 8u)) {
        return CO_ERR_ARGUMENT;
    }
    int result = CO_OK;
    REG_CRITICAL_ENTER();
    if ((can->tx_head - can->tx_tail) >= BXCAN_TX_QUEUE) {
        can->counters.tx_queue_full++;
        result = CO_ERR_TX_FULL;
    } else {
        can->tx[can->tx_head & (BXCAN_TX_QUEUE - 1u)] = *frame;
        can->tx_head = can->tx_head + 1u;
        drain_tx(can); /* a free mailbox takes it now, behind whatever was queued */
    }
    REG_CRITICAL_EXIT();
    return result;
}

void bxcan_tx_isr(bxcan *can)
{
    uint32_t tsr = REG_RD(R(can, CAN_TSR));
    uint32_t acknowledge = 0;
    for (uint32_t box = 0; box < BXCAN_MAILBOXES; box++) {
        if ((tsr & CAN_TSR_RQCP(box)) != 0u) {
            if ((tsr & CAN_TSR_TERR(box)) != 0u) {
                can->counters.tx_errors++;
            }
            acknowledge |= CAN_TSR_RQCP(box); /* write 1 clears RQCP, TXOK, ALST, TERR */
        }
    }
    if (acknowledge != 0u) {
        REG_WR(R(can, CAN_TSR), acknowledge);
    }
    drain_tx(can);
}

void bxcan_rx0_isr(bxcan *can)
{
    co_time_us now = can->now_us(); /* one latch for the frames pending at this interrupt */
    uint32_t rfr = REG_RD(R(can, CAN_RF0R));
    if ((rfr & CAN_RFR_FOVR) != 0u) {
        can->counters.rx_fifo_overruns++;
        REG_WR(R(can, CAN_RF0R), CAN_RFR_FOVR); /* write 1 clears FOVR (and FULL) */
    }
    while ((REG_RD(R(can, CAN_RF0R)) & CAN_RFR_FMP_MASK) != 0u) {
        uint32_t rir = REG_RD(R(can, CAN_RI0R));
        uint32_t rdtr = REG_RD(R(can, CAN_RDT0R));
        uint32_t low = REG_RD(R(can, CAN_RDL0R));
        uint32_t high = REG_RD(R(can, CAN_RDH0R));
        REG_WR(R(can, CAN_RF0R), CAN_RFR_RFOM); /* release the output mailbox */
        if ((rir & (CAN_RIR_IDE | CAN_RIR_RTR)) != 0u) {
            can->counters.rx_rejected++; /* the list filters pass neither; a stray one is not ours */
            continue;
        }
        co_frame frame = {.id = (uint16_t)(rir >> CAN_RIR_STID_SHIFT)};
        uint8_t len = (uint8_t)(rdtr & 0xFu);
        frame.length = (len > 8u) ? 8u : len;
        for (uint32_t i = 0; i < 4u; i++) {
            frame.data[i] = (uint8_t)(low >> (8u * i));
            frame.data[4u + i] = (uint8_t)(high >> (8u * i));
        }
        can->counters.rx_frames++;
        if ((can->rx_head - can->rx_tail) >= BXCAN_RX_QUEUE) {
            can->counters.rx_queue_overruns++;
            continue;
        }
        bxcan_rx_entry *entry = &can->rx[can->rx_head & (BXCAN_RX_QUEUE - 1u)];
        entry->frame = frame;
        entry->rx_time_us = now;
        can->rx_head = can->rx_head + 1u;
    }
}

bool bxcan_receive(bxcan *can, co_frame *frame, co_time_us *rx_time_us)
{
    if (can->rx_tail == can->rx_head) {
        return false;
    }
    const bxcan_rx_entry *entry = &can->rx[can->rx_tail & (BXCAN_RX_QUEUE - 1u)];
    *frame = entry->frame;
    *rx_time_us = entry->rx_time_us;
    can->rx_tail = can->rx_tail + 1u;
    return true;
}

static void error_edges(bxcan *can, uint32_t esr)
{
    uint32_t rising = esr & ~can->last_esr;
    if ((rising & CAN_ESR_EWGF) != 0u) {
        can->counters.error_warning++;
    }
    if ((rising & CAN_ESR_EPVF) != 0u) {
        can->counters.error_passive++;
    }
    if ((rising & CAN_ESR_BOFF) != 0u) {
        can->counters.bus_off++;
        can->bus_off = true;
        can->bus_off_us = 0;
    }
    can->last_esr = esr & (CAN_ESR_EWGF | CAN_ESR_EPVF | CAN_ESR_BOFF);
}

void bxcan_sce_isr(bxcan *can)
{
    error_edges(can, REG_RD(R(can, CAN_ESR)));
    REG_WR(R(can, CAN_MSR), CAN_MSR_ERRI); /* write 1 clears the error interrupt */
}

void bxcan_poll(bxcan *can, uint32_t elapsed_us)
{
    uint32_t esr = REG_RD(R(can, CAN_ESR));
    error_edges(can, esr);
    if (!can->bus_off) {
        return;
    }
    if ((esr & CAN_ESR_BOFF) == 0u) {
        can->bus_off = false; /* the controller is back (a recovery finished) */
        return;
    }
    can->bus_off_us += elapsed_us;
    if (can->bus_off_us < BXCAN_BUS_OFF_HOLD_US) {
        return;
    }
    /* RM0090 32.7.6 with ABOM = 0: enter and leave initialisation mode; the controller then waits
     * for 128 occurrences of 11 recessive bits before it is error active again */
    can->bus_off_us = 0;
    can->counters.recoveries++;
    REG_SET(R(can, CAN_MCR), CAN_MCR_INRQ);
    (void)wait_inak(can, true);
    REG_CLEAR(R(can, CAN_MCR), CAN_MCR_INRQ);
    (void)wait_inak(can, false);
}

bxcan_state bxcan_error_state(const bxcan *can, uint8_t *tec, uint8_t *rec)
{
    uint32_t esr = REG_RD(R(can, CAN_ESR));
    if (tec != NULL) {
        *tec = (uint8_t)(esr >> CAN_ESR_TEC_SHIFT);
    }
    if (rec != NULL) {
        *rec = (uint8_t)(esr >> CAN_ESR_REC_SHIFT);
    }
    if ((esr & CAN_ESR_BOFF) != 0u) {
        return BXCAN_BUS_OFF;
    }
    if ((esr & CAN_ESR_EPVF) != 0u) {
        return BXCAN_ERROR_PASSIVE;
    }
    return ((esr & CAN_ESR_EWGF) != 0u) ? BXCAN_ERROR_WARNING : BXCAN_ERROR_ACTIVE;
}
