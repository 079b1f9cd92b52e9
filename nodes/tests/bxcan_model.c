/* Register-level model of bxCAN: see bxcan_model.h. Bits: stm32f405_regs.h (RM0090 32.9). */
#include "bxcan_model.h"

#include <string.h>

#include "reg_access.h"
#include "stm32f405_regs.h"

typedef struct mailbox {
    uint32_t tir, tdtr, tdlr, tdhr;
    uint32_t order; /* request sequence number, for TXFP */
} mailbox;

typedef struct fifo_entry {
    uint32_t rir, rdtr, rdlr, rdhr;
} fifo_entry;

static struct {
    uint32_t base;
    uint32_t mcr, msr, tsr, ier, btr, fmr, fm1r, fs1r, ffa1r, fa1r;
    uint32_t fr[CAN_FILTER_BANKS][2];
    uint32_t tec, rec;
    mailbox tx[3];
    uint32_t request_sequence;
    fifo_entry fifo[3];
    unsigned fifo_count;
    bool fovr;
    bool stuck, ack;
    bool recovering;        /* bus-off: waiting for 128 x 11 recessive bits */
    bool software_released; /* ABOM = 0: software left initialisation during bus-off */
    unsigned recessive;
    unsigned illegal;
    model_bus_frame sent[MODEL_BUS_LOG];
    unsigned sent_count;
} m;

static bool in_init(void) { return (m.msr & CAN_MSR_INAK) != 0u; }
static bool bus_off(void) { return m.tec > 255u; }

static uint32_t esr(void)
{
    uint32_t value = ((m.tec > 255u ? 255u : m.tec) << CAN_ESR_TEC_SHIFT) | (m.rec << CAN_ESR_REC_SHIFT);
    if ((m.tec >= 96u) || (m.rec >= 96u)) {
        value |= CAN_ESR_EWGF;
    }
    if ((m.tec > 127u) || (m.rec > 127u)) {
        value |= CAN_ESR_EPVF;
    }
    if (bus_off()) {
        value |= CAN_ESR_BOFF;
    }
    return value;
}

static uint32_t last_error_flags;
static void update_erri(void)
{
    uint32_t flags = esr() & (CAN_ESR_EWGF | CAN_ESR_EPVF | CAN_ESR_BOFF);
    uint32_t rising = flags & ~last_error_flags;
    uint32_t enabled = ((m.ier & CAN_IER_EWGIE) ? CAN_ESR_EWGF : 0u) | ((m.ier & CAN_IER_EPVIE) ? CAN_ESR_EPVF : 0u) |
                       ((m.ier & CAN_IER_BOFIE) ? CAN_ESR_BOFF : 0u);
    if ((rising & enabled) != 0u) {
        m.msr |= CAN_MSR_ERRI;
    }
    last_error_flags = flags;
}

void model_reset(uint32_t base)
{
    memset(&m, 0, sizeof m);
    m.base = base;
    m.mcr = 0x00010002u; /* reset values (RM0090 32.9.2): SLEEP, DBF */
    m.msr = 0x00000C02u; /* SLAK */
    m.tsr = 0x1C000000u; /* TME0-2 */
    m.btr = 0x01230000u;
    m.fmr = 0x2A1C0E01u; /* FINIT, CAN2SB = 14 */
    m.ack = true;
    last_error_flags = 0;
}

void model_set_stuck(bool stuck) { m.stuck = stuck; }
void model_set_ack(bool ack) { m.ack = ack; }
unsigned model_illegal_writes(void) { return m.illegal; }
unsigned model_fifo_level(void) { return m.fifo_count; }
bool model_in_init(void) { return in_init(); }
bool model_bus_off(void) { return bus_off(); }
unsigned model_sent_count(void) { return m.sent_count; }
const model_bus_frame *model_sent(unsigned index) { return (index < m.sent_count) ? &m.sent[index] : NULL; }

void model_set_error_counters(uint32_t tec, uint32_t rec)
{
    m.tec = tec;
    m.rec = rec;
    update_erri();
}

static void leave_bus_off(void)
{
    m.tec = 0;
    m.rec = 0;
    m.recovering = false;
    m.software_released = false;
    m.recessive = 0;
    update_erri();
}

void model_recessive_sequences(unsigned n)
{
    if (!bus_off()) {
        return;
    }
    bool automatic = (m.mcr & CAN_MCR_ABOM) != 0u;
    if (!automatic && !m.software_released) {
        return; /* ABOM = 0: nothing happens until software enters and leaves initialisation */
    }
    m.recessive += n;
    if (m.recessive >= 128u) {
        leave_bus_off();
    }
}

/* --- filters --- */
static bool match16(uint32_t word, uint32_t mask, const model_bus_frame *f)
{
    uint32_t image = f->extended ? ((((f->id >> 18) & 0x7FFu) << 5) | (1u << 3) | ((f->id >> 15) & 0x7u))
                                 : ((f->id & 0x7FFu) << 5);
    image |= f->rtr ? (1u << 4) : 0u;
    return ((image ^ word) & mask & 0xFFFFu) == 0u;
}

static bool match32(uint32_t word, uint32_t mask, const model_bus_frame *f)
{
    uint32_t image = f->extended ? ((f->id << 3) | (1u << 2)) : ((f->id & 0x7FFu) << 21);
    image |= f->rtr ? (1u << 1) : 0u;
    return ((image ^ word) & mask) == 0u;
}

static bool accepted_fifo0(const model_bus_frame *f, uint32_t *fmi)
{
    uint32_t number = 0;
    for (uint32_t bank = 0; bank < CAN1_FILTER_BANKS; bank++) {
        bool list = (m.fm1r & BIT(bank)) != 0u;
        bool scale32 = (m.fs1r & BIT(bank)) != 0u;
        bool active = (m.fa1r & BIT(bank)) != 0u;
        bool fifo0 = (m.ffa1r & BIT(bank)) == 0u;
        uint32_t r1 = m.fr[bank][0];
        uint32_t r2 = m.fr[bank][1];
        /* filter numbers count only within the FIFO, over active and inactive banks alike */
        unsigned filters = scale32 ? (list ? 2u : 1u) : (list ? 4u : 2u);
        if (active && fifo0) {
            bool hit = false;
            unsigned which = 0;
            if (scale32 && list) {
                if (match32(r1, 0xFFFFFFFFu, f)) { hit = true; which = 0; }
                else if (match32(r2, 0xFFFFFFFFu, f)) { hit = true; which = 1; }
            } else if (scale32) {
                hit = match32(r1, r2, f);
            } else if (list) {
                uint32_t words[4] = {r1 & 0xFFFFu, r1 >> 16, r2 & 0xFFFFu, r2 >> 16};
                for (unsigned k = 0; k < 4u && !hit; k++) {
                    if (match16(words[k], 0xFFFFu, f)) { hit = true; which = k; }
                }
            } else {
                if (match16(r1 & 0xFFFFu, r1 >> 16, f)) { hit = true; which = 0; }
                else if (match16(r2 & 0xFFFFu, r2 >> 16, f)) { hit = true; which = 1; }
            }
            if (hit) {
                *fmi = number + which;
                return true;
            }
        }
        if (fifo0) {
            number += filters;
        }
    }
    return false;
}

bool model_deliver(const model_bus_frame *f)
{
    if (in_init() || bus_off() || ((m.mcr & CAN_MCR_SLEEP) != 0u) || ((m.fmr & CAN_FMR_FINIT) != 0u)) {
        return false;
    }
    uint32_t fmi = 0;
    if (!accepted_fifo0(f, &fmi)) {
        return false;
    }
    fifo_entry entry = {0};
    entry.rir = f->extended ? ((f->id << 3) | CAN_RIR_IDE) : (f->id << CAN_RIR_STID_SHIFT);
    entry.rir |= f->rtr ? CAN_RIR_RTR : 0u;
    entry.rdtr = (uint32_t)(f->length & 0xFu) | (fmi << 8);
    for (unsigned i = 0; i < 4u; i++) {
        entry.rdlr |= (uint32_t)f->data[i] << (8u * i);
        entry.rdhr |= (uint32_t)f->data[4u + i] << (8u * i);
    }
    if (m.fifo_count < 3u) {
        m.fifo[m.fifo_count++] = entry;
    } else {
        m.fovr = true;
        if ((m.mcr & CAN_MCR_RFLM) == 0u) {
            m.fifo[2] = entry; /* RFLM = 0: the newest message is overwritten */
        }
    }
    return true;
}

/* --- transmission --- */
unsigned model_bus_step(void)
{
    if (in_init() || bus_off()) {
        return 0;
    }
    unsigned sent = 0;
    for (;;) {
        int best = -1;
        for (unsigned box = 0; box < 3u; box++) {
            if ((m.tx[box].tir & CAN_TIR_TXRQ) == 0u || (m.tsr & CAN_TSR_TME(box)) != 0u) {
                continue;
            }
            if (best < 0) {
                best = (int)box;
                continue;
            }
            bool fifo = (m.mcr & CAN_MCR_TXFP) != 0u;
            bool earlier = fifo ? (m.tx[box].order < m.tx[best].order)
                                : ((m.tx[box].tir >> 21) < (m.tx[best].tir >> 21));
            if (earlier) {
                best = (int)box;
            }
        }
        if (best < 0) {
            return sent;
        }
        unsigned box = (unsigned)best;
        if (!m.ack) {
            m.tec += 8u; /* no acknowledgement: transmitter error (error passive stops at 128 for ACK errors
                            in the standard; this model lets it climb to show bus-off) */
            m.tsr |= CAN_TSR_TERR(box) | CAN_TSR_RQCP(box);
            update_erri();
            if ((m.mcr & CAN_MCR_NART) != 0u || bus_off()) {
                if ((m.mcr & CAN_MCR_NART) != 0u) {
                    m.tsr |= CAN_TSR_TME(box);
                    m.tx[box].tir &= ~CAN_TIR_TXRQ;
                }
            }
            return sent; /* one attempt per step */
        }
        model_bus_frame *f = &m.sent[m.sent_count < MODEL_BUS_LOG ? m.sent_count : MODEL_BUS_LOG - 1u];
        uint32_t tir = m.tx[box].tir;
        f->extended = (tir & CAN_RIR_IDE) != 0u;
        f->id = f->extended ? (tir >> 3) : (tir >> CAN_RIR_STID_SHIFT);
        f->rtr = (tir & CAN_RIR_RTR) != 0u;
        f->length = (uint8_t)(m.tx[box].tdtr & 0xFu);
        for (unsigned i = 0; i < 4u; i++) {
            f->data[i] = (uint8_t)(m.tx[box].tdlr >> (8u * i));
            f->data[4u + i] = (uint8_t)(m.tx[box].tdhr >> (8u * i));
        }
        if (m.sent_count < MODEL_BUS_LOG) {
            m.sent_count++;
        }
        if (m.tec > 0u) {
            m.tec--;
        }
        update_erri();
        m.tx[box].tir &= ~CAN_TIR_TXRQ;
        m.tsr &= ~CAN_TSR_TERR(box);
        m.tsr |= CAN_TSR_TME(box) | CAN_TSR_RQCP(box) | CAN_TSR_TXOK(box);
        sent++;
    }
}

bool model_irq_tx(void)
{
    uint32_t rqcp = CAN_TSR_RQCP(0) | CAN_TSR_RQCP(1) | CAN_TSR_RQCP(2);
    return ((m.ier & CAN_IER_TMEIE) != 0u) && ((m.tsr & rqcp) != 0u);
}

bool model_irq_rx0(void)
{
    return (((m.ier & CAN_IER_FMPIE0) != 0u) && (m.fifo_count > 0u)) || (((m.ier & CAN_IER_FOVIE0) != 0u) && m.fovr);
}

bool model_irq_sce(void) { return ((m.ier & CAN_IER_ERRIE) != 0u) && ((m.msr & CAN_MSR_ERRI) != 0u); }

/* --- register interface --- */
uint32_t reg_model_read(uint32_t address)
{
    uint32_t offset = address - m.base;
    if ((offset >= CAN_FR1(0)) && (offset < CAN_FR1(CAN_FILTER_BANKS))) {
        return m.fr[(offset - CAN_FR1(0)) / 8u][((offset - CAN_FR1(0)) % 8u) / 4u];
    }
    for (unsigned box = 0; box < 3u; box++) {
        if (offset == CAN_TIR(box)) return m.tx[box].tir;
        if (offset == CAN_TDTR(box)) return m.tx[box].tdtr;
        if (offset == CAN_TDLR(box)) return m.tx[box].tdlr;
        if (offset == CAN_TDHR(box)) return m.tx[box].tdhr;
    }
    const fifo_entry *head = &m.fifo[0];
    switch (offset) {
    case CAN_MCR: return m.mcr;
    case CAN_MSR: return m.msr;
    case CAN_TSR: return m.tsr;
    case CAN_RF0R:
        return m.fifo_count | ((m.fifo_count == 3u) ? CAN_RFR_FULL : 0u) | (m.fovr ? CAN_RFR_FOVR : 0u);
    case CAN_IER: return m.ier;
    case CAN_ESR: return esr();
    case CAN_BTR: return m.btr;
    case CAN_RI0R: return m.fifo_count ? head->rir : 0u;
    case CAN_RDT0R: return m.fifo_count ? head->rdtr : 0u;
    case CAN_RDL0R: return m.fifo_count ? head->rdlr : 0u;
    case CAN_RDH0R: return m.fifo_count ? head->rdhr : 0u;
    case CAN_FMR: return m.fmr;
    case CAN_FM1R: return m.fm1r;
    case CAN_FS1R: return m.fs1r;
    case CAN_FFA1R: return m.ffa1r;
    case CAN_FA1R: return m.fa1r;
    default: return 0u;
    }
}

static void write_mcr(uint32_t value)
{
    bool was_init_request = (m.mcr & CAN_MCR_INRQ) != 0u;
    m.mcr = value & 0x000180FFu;
    if ((value & CAN_MCR_RESET) != 0u) {
        uint32_t base = m.base;
        model_reset(base);
        return;
    }
    if (m.stuck) {
        return;
    }
    if ((value & CAN_MCR_INRQ) != 0u) {
        m.msr = (m.msr & ~CAN_MSR_SLAK) | CAN_MSR_INAK;
        m.mcr &= ~CAN_MCR_SLEEP;
    } else {
        if (was_init_request && bus_off()) {
            m.software_released = true; /* RM0090 32.7.6: recovery starts when software leaves init */
        }
        m.msr &= ~CAN_MSR_INAK;
        if ((value & CAN_MCR_SLEEP) != 0u) {
            m.msr |= CAN_MSR_SLAK;
        } else {
            m.msr &= ~CAN_MSR_SLAK;
        }
    }
}

void reg_model_write(uint32_t address, uint32_t value)
{
    uint32_t offset = address - m.base;
    bool filter_init = (m.fmr & CAN_FMR_FINIT) != 0u;
    if ((offset >= CAN_FR1(0)) && (offset < CAN_FR1(CAN_FILTER_BANKS))) {
        uint32_t bank = (offset - CAN_FR1(0)) / 8u;
        if (!filter_init && ((m.fa1r & BIT(bank)) != 0u)) {
            m.illegal++; /* an active bank changes only in filter initialisation mode */
            return;
        }
        m.fr[bank][((offset - CAN_FR1(0)) % 8u) / 4u] = value;
        return;
    }
    for (unsigned box = 0; box < 3u; box++) {
        bool empty = (m.tsr & CAN_TSR_TME(box)) != 0u;
        uint32_t *target = NULL;
        if (offset == CAN_TIR(box)) target = &m.tx[box].tir;
        if (offset == CAN_TDTR(box)) target = &m.tx[box].tdtr;
        if (offset == CAN_TDLR(box)) target = &m.tx[box].tdlr;
        if (offset == CAN_TDHR(box)) target = &m.tx[box].tdhr;
        if (target == NULL) {
            continue;
        }
        if (!empty) {
            m.illegal++; /* a pending mailbox is write protected */
            return;
        }
        *target = value;
        if ((offset == CAN_TIR(box)) && ((value & CAN_TIR_TXRQ) != 0u)) {
            m.tsr &= ~(CAN_TSR_TME(box) | CAN_TSR_RQCP(box) | CAN_TSR_TXOK(box) | CAN_TSR_TERR(box));
            m.tx[box].order = m.request_sequence++;
        }
        return;
    }
    switch (offset) {
    case CAN_MCR: write_mcr(value); return;
    case CAN_MSR: m.msr &= ~(value & (CAN_MSR_ERRI | BIT(3) | BIT(4))); return; /* rc_w1 */
    case CAN_TSR: {
        for (unsigned box = 0; box < 3u; box++) {
            if ((value & CAN_TSR_RQCP(box)) != 0u) {
                m.tsr &= ~(CAN_TSR_RQCP(box) | CAN_TSR_TXOK(box) | CAN_TSR_ALST(box) | CAN_TSR_TERR(box));
            }
            if (((value & CAN_TSR_ABRQ(box)) != 0u) && ((m.tsr & CAN_TSR_TME(box)) == 0u)) {
                m.tx[box].tir &= ~CAN_TIR_TXRQ;
                m.tsr |= CAN_TSR_TME(box) | CAN_TSR_RQCP(box);
            }
        }
        return;
    }
    case CAN_RF0R:
        if ((value & CAN_RFR_FOVR) != 0u) {
            m.fovr = false;
        }
        if (((value & CAN_RFR_RFOM) != 0u) && (m.fifo_count > 0u)) {
            memmove(&m.fifo[0], &m.fifo[1], sizeof m.fifo[0] * 2u);
            m.fifo_count--;
        }
        return;
    case CAN_IER: m.ier = value; update_erri(); return;
    case CAN_BTR:
        if (!in_init()) {
            m.illegal++; /* BTR is writable in initialisation mode only */
            return;
        }
        m.btr = value;
        return;
    case CAN_FMR: m.fmr = value; return;
    case CAN_FM1R: case CAN_FS1R: case CAN_FFA1R:
        if (!filter_init) {
            m.illegal++;
            return;
        }
        if (offset == CAN_FM1R) m.fm1r = value;
        if (offset == CAN_FS1R) m.fs1r = value;
        if (offset == CAN_FFA1R) m.ffa1r = value;
        return;
    case CAN_FA1R: m.fa1r = value; return;
    default: m.illegal++; return;
    }
}
