/* I2C1/I2C3 + LSM303AGR model: see i2c_model.h. */
#include "i2c_model.h"

#include <string.h>

#include "stm32f405_regs.h"

typedef struct slave {
    uint8_t regs[128];
    uint8_t pointer;
    bool pointer_set, increment;
} slave;

typedef struct bus_model {
    uint32_t cr1, cr2, ccr, trise, sr1, dr, shift;
    bool msl, busy, tra;
    bool sb_read, addr_read; /* SR1 read while SB / ADDR set: the clearing sequence's first half */
    bool present, berr_next, stuck, stall;
    bool receiving, shift_full, last;
    slave *target;
    slave acc, mag;
    uint32_t swrst;
} bus_model;

static struct {
    bus_model bus[I2C_MODEL_BUSES];
    uint32_t illegal, protocol_errors;
    uint64_t now_us;
    uint32_t rcc_apb1enr;
} m;

static void device_reset(bus_model *b)
{
    memset(&b->acc, 0, sizeof b->acc);
    memset(&b->mag, 0, sizeof b->mag);
    b->acc.regs[0x0F] = 0x33u;
    b->mag.regs[0x4F] = 0x40u;
    b->acc.regs[0x20] = 0x07u; /* CTRL_REG1_A reset value */
    b->mag.regs[0x60] = 0x03u; /* CFG_REG_A_M: idle */
}

static void peripheral_reset(bus_model *b)
{
    b->cr1 = b->cr2 = b->ccr = b->trise = b->sr1 = b->dr = b->shift = 0;
    b->msl = b->tra = b->sb_read = b->addr_read = false;
    b->receiving = b->shift_full = b->last = false;
    b->target = NULL;
    b->busy = false;
}

void i2c_model_reset(void)
{
    memset(&m, 0, sizeof m);
    for (unsigned i = 0; i < I2C_MODEL_BUSES; i++) {
        m.bus[i].present = true;
        device_reset(&m.bus[i]);
    }
}

void i2c_model_set_time(uint64_t now_us) { m.now_us = now_us; }
void i2c_model_present(unsigned bus, bool present) { m.bus[bus].present = present; }
void i2c_model_set_id(unsigned bus, uint8_t who_am_i_a) { m.bus[bus].acc.regs[0x0F] = who_am_i_a; }
void i2c_model_bus_error(unsigned bus) { m.bus[bus].berr_next = true; }
void i2c_model_stall(unsigned bus, bool stall) { m.bus[bus].stall = stall; }
uint32_t i2c_model_illegal(void) { return m.illegal; }
uint32_t i2c_model_protocol_errors(void) { return m.protocol_errors; }
uint32_t i2c_model_swrst(unsigned bus) { return m.bus[bus].swrst; }
bool i2c_model_busy(unsigned bus) { return m.bus[bus].busy; }

void i2c_model_set_axes(unsigned bus, const int16_t mag[3], const int16_t acc[3])
{
    bus_model *b = &m.bus[bus];
    for (unsigned i = 0; i < 3u; i++) {
        b->mag.regs[0x68 + 2 * i] = (uint8_t)((uint16_t)mag[i] & 0xFFu);
        b->mag.regs[0x69 + 2 * i] = (uint8_t)((uint16_t)mag[i] >> 8);
        b->acc.regs[0x28 + 2 * i] = (uint8_t)((uint16_t)acc[i] & 0xFFu);
        b->acc.regs[0x29 + 2 * i] = (uint8_t)((uint16_t)acc[i] >> 8);
    }
}

uint8_t i2c_model_register(unsigned bus, uint8_t address, uint8_t reg)
{
    const bus_model *b = &m.bus[bus];
    return (address == 0x19u) ? b->acc.regs[reg & 0x7Fu] : b->mag.regs[reg & 0x7Fu];
}

static int bus_index(uint32_t address, uint32_t *offset)
{
    if ((address >= I2C1_BASE) && (address < I2C1_BASE + 0x28u)) {
        *offset = address - I2C1_BASE;
        return 0;
    }
    if ((address >= I2C3_BASE) && (address < I2C3_BASE + 0x28u)) {
        *offset = address - I2C3_BASE;
        return 1;
    }
    return -1;
}

uint32_t i2c_model_reg(unsigned bus, uint32_t offset)
{
    const bus_model *b = &m.bus[bus];
    switch (offset) {
    case 0x00u: return b->cr1;
    case 0x04u: return b->cr2;
    case 0x1Cu: return b->ccr;
    case 0x20u: return b->trise;
    case 0x14u: return b->sr1;
    default: return 0u;
    }
}

static uint8_t slave_read(slave *s)
{
    uint8_t byte = s->regs[s->pointer & 0x7Fu];
    if (s->increment) {
        s->pointer = (uint8_t)((s->pointer + 1u) & 0x7Fu);
    }
    return byte;
}

static void slave_write(bus_model *b, slave *s, uint8_t byte)
{
    if (!s->pointer_set) {
        s->pointer_set = true;
        s->increment = (s == &b->mag) || ((byte & 0x80u) != 0u);
        s->pointer = byte & 0x7Fu;
        return;
    }
    uint8_t reg = s->pointer & 0x7Fu;
    if (!(((s == &b->acc) && (reg == 0x0Fu)) || ((s == &b->mag) && (reg == 0x4Fu)))) {
        s->regs[reg] = byte; /* WHO_AM_I is read-only */
    }
    if (s->increment) {
        s->pointer = (uint8_t)((s->pointer + 1u) & 0x7Fu);
    }
}

/* The master receiver's shifting: a byte into DR, the next into the shift register, ACK sampled per byte. */
static void advance(bus_model *b)
{
    for (;;) {
        bool dr_full = (b->sr1 & I2C_SR1_RXNE) != 0u;
        bool can_receive = b->receiving && (b->target != NULL) && !b->last;
        if (!dr_full && b->shift_full) {
            b->dr = b->shift;
            b->shift_full = false;
            b->sr1 |= I2C_SR1_RXNE;
        } else if (!dr_full && can_receive) {
            b->dr = slave_read(b->target);
            b->last = (b->cr1 & I2C_CR1_ACK) == 0u;
            b->sr1 |= I2C_SR1_RXNE;
        } else if (dr_full && !b->shift_full && can_receive) {
            b->shift = slave_read(b->target);
            b->last = (b->cr1 & I2C_CR1_ACK) == 0u;
            b->shift_full = true;
        } else {
            break;
        }
    }
    if (((b->sr1 & I2C_SR1_RXNE) != 0u) && b->shift_full) {
        b->sr1 |= I2C_SR1_BTF;
    } else {
        b->sr1 &= ~I2C_SR1_BTF;
    }
}

static void stop(bus_model *b)
{
    if (b->receiving && !b->last) {
        m.protocol_errors++; /* the slave's last byte was ACKed: it still drives SDA */
    }
    b->msl = false;
    b->tra = false;
    b->receiving = false;
    b->target = NULL;
    b->busy = b->stuck;
    b->sr1 &= ~(I2C_SR1_TXE | I2C_SR1_BTF);
}

uint32_t reg_model_read(uint32_t address);
void reg_model_write(uint32_t address, uint32_t value);

uint32_t reg_model_read(uint32_t address)
{
    if (address == RCC_APB1ENR) {
        return m.rcc_apb1enr;
    }
    uint32_t offset = 0;
    int index = bus_index(address, &offset);
    if (index < 0) {
        m.illegal++;
        return 0u;
    }
    bus_model *b = &m.bus[index];
    switch (offset) {
    case 0x00u: return b->cr1;
    case 0x04u: return b->cr2;
    case 0x1Cu: return b->ccr;
    case 0x20u: return b->trise;
    case 0x14u:
        b->sb_read = (b->sr1 & I2C_SR1_SB) != 0u;
        b->addr_read = (b->sr1 & I2C_SR1_ADDR) != 0u;
        return b->sr1;
    case 0x18u: {
        uint32_t sr2 = (b->msl ? I2C_SR2_MSL : 0u) | (b->busy ? I2C_SR2_BUSY : 0u) | (b->tra ? I2C_SR2_TRA : 0u);
        if (b->addr_read && ((b->sr1 & I2C_SR1_ADDR) != 0u)) {
            b->sr1 &= ~I2C_SR1_ADDR;
            b->addr_read = false;
            if (b->tra) {
                b->sr1 |= I2C_SR1_TXE;
            } else {
                b->receiving = true;
                advance(b);
            }
        }
        return sr2;
    }
    case 0x10u: {
        if ((b->sr1 & I2C_SR1_RXNE) == 0u) {
            m.illegal++; /* nothing received */
            return b->dr;
        }
        uint32_t value = b->dr;
        b->sr1 &= ~(I2C_SR1_RXNE | I2C_SR1_BTF);
        advance(b);
        return value;
    }
    default:
        m.illegal++;
        return 0u;
    }
}

void reg_model_write(uint32_t address, uint32_t value)
{
    if (address == RCC_APB1ENR) {
        m.rcc_apb1enr = value;
        return;
    }
    uint32_t offset = 0;
    int index = bus_index(address, &offset);
    if (index < 0) {
        m.illegal++;
        return;
    }
    bus_model *b = &m.bus[index];
    switch (offset) {
    case 0x00u:
        if ((value & I2C_CR1_SWRST) != 0u) {
            peripheral_reset(b);
            b->stuck = false;
            b->swrst++;
            b->cr1 = I2C_CR1_SWRST;
            return;
        }
        if ((value & I2C_CR1_PE) == 0u) {
            b->cr1 = value;
            return;
        }
        if (((b->cr1 & I2C_CR1_PE) == 0u) && ((b->cr2 == 0u) || (b->ccr == 0u))) {
            m.illegal++; /* enabled before FREQ and CCR were set */
        }
        b->cr1 = value;
        if ((value & I2C_CR1_STOP) != 0u) {
            stop(b);
            b->cr1 &= ~I2C_CR1_STOP; /* cleared by hardware when the STOP is sent */
        }
        if ((value & I2C_CR1_START) != 0u) {
            if (!b->stall && !(b->busy && !b->msl)) {
                b->sr1 |= I2C_SR1_SB;
                b->msl = true;
                b->busy = true;
                b->receiving = false;
                b->shift_full = false;
                b->last = false;
                b->sr1 &= ~(I2C_SR1_RXNE | I2C_SR1_BTF | I2C_SR1_TXE);
                b->cr1 &= ~I2C_CR1_START;
            }
        }
        advance(b); /* an ACK change applies to the next byte received */
        return;
    case 0x04u: b->cr2 = value; return;
    case 0x1Cu: b->ccr = value; return;
    case 0x20u: b->trise = value; return;
    case 0x14u: b->sr1 &= value | ~(uint32_t)I2C_SR1_ERRORS; return; /* rc_w0 */
    case 0x10u:
        if (((b->sr1 & I2C_SR1_SB) != 0u) && b->sb_read) { /* the address byte */
            b->sr1 &= ~I2C_SR1_SB;
            b->sb_read = false;
            uint8_t slave_address = (uint8_t)(value >> 1);
            bool read = (value & 1u) != 0u;
            if (b->berr_next) {
                b->berr_next = false;
                b->stuck = true;
                b->sr1 |= I2C_SR1_BERR;
                b->msl = false; /* the peripheral drops mastership on a misplaced START/STOP */
                return;
            }
            slave *s = (slave_address == 0x19u) ? &b->acc : (slave_address == 0x1Eu) ? &b->mag : NULL;
            if (!b->present || (s == NULL)) {
                b->sr1 |= I2C_SR1_AF;
                return;
            }
            if (!read) {
                s->pointer_set = false;
            }
            b->target = s;
            b->tra = !read;
            b->sr1 |= I2C_SR1_ADDR;
            return;
        }
        if (b->tra && (b->target != NULL) && ((b->sr1 & I2C_SR1_ADDR) == 0u)) {
            slave_write(b, b->target, (uint8_t)value);
            b->sr1 |= I2C_SR1_TXE | I2C_SR1_BTF;
            return;
        }
        m.illegal++;
        return;
    default:
        m.illegal++;
        return;
    }
}
