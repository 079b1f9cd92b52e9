/* Pulse input capture: see pulse_capture.h (registers from RM0090, TIM2 to TIM5). */
#include "pulse_capture.h"

#include <string.h>

#include "reg_access.h"
#include "stm32f405_regs.h"

static const uint32_t CC_IF[PULSE_CHANNELS] = {TIM_SR_CC1IF, TIM_SR_CC2IF};
static const uint32_t CC_OF[PULSE_CHANNELS] = {TIM_SR_CC1OF, TIM_SR_CC2OF};

int pulse_capture_init(pulse_capture *pc, uint32_t base, uint32_t timer_hz, uint8_t channels)
{
    if ((timer_hz < 1000000u) || ((timer_hz % 1000000u) != 0u) || ((channels & 0x3u) == 0u)) {
        return -1;
    }
    memset(pc, 0, sizeof *pc);
    pc->base = base;
    pc->channels = channels & 0x3u;
    if (base == TIM5_BASE) {
        REG_SET(RCC_APB1ENR, RCC_APB1ENR_TIM5EN);
    }
    REG_WR(TIM_CR1(base), 0u);
    REG_WR(TIM_CCER(base), 0u); /* CCxS is writable only while CCxE = 0 */
    uint32_t ccmr1 = 0u;
    uint32_t ccer = 0u;
    uint32_t dier = 0u;
    if ((pc->channels & 0x1u) != 0u) {
        ccmr1 |= TIM_CCMR1_CC1S_TI1 | TIM_CCMR1_IC1F_N8;
        ccer |= TIM_CCER_CC1E; /* CC1P = CC1NP = 0: rising edge */
        dier |= TIM_DIER_CC1IE;
    }
    if ((pc->channels & 0x2u) != 0u) {
        ccmr1 |= TIM_CCMR1_CC2S_TI2 | TIM_CCMR1_IC2F_N8;
        ccer |= TIM_CCER_CC2E;
        dier |= TIM_DIER_CC2IE;
    }
    REG_WR(TIM_CCMR1(base), ccmr1);
    REG_WR(TIM_PSC(base), timer_hz / 1000000u - 1u);
    REG_WR(TIM_ARR(base), 0xFFFFFFFFu);
    REG_WR(TIM_EGR(base), TIM_EGR_UG); /* load the prescaler, counter to 0 */
    REG_WR(TIM_SR(base), 0u);          /* UG set UIF; and no stale capture flags */
    REG_WR(TIM_CCER(base), ccer);
    REG_WR(TIM_DIER(base), dier);
    REG_WR(TIM_CR1(base), TIM_CR1_CEN);
    return 0;
}

void pulse_capture_isr(pulse_capture *pc)
{
    uint32_t sr = REG_RD(TIM_SR(pc->base));
    for (unsigned k = 0; k < PULSE_CHANNELS; k++) {
        if (((pc->channels >> k) & 1u) == 0u) {
            continue;
        }
        if ((sr & CC_IF[k]) != 0u) {
            pulse_channel *ch = &pc->channel[k];
            ch->last_edge = REG_RD((k == 0u) ? TIM_CCR1(pc->base) : TIM_CCR2(pc->base)); /* clears CCxIF */
            ch->edges = ch->edges + 1u;
            ch->seen = true;
        }
        if ((sr & CC_OF[k]) != 0u) {
            pc->channel[k].overcaptures = pc->channel[k].overcaptures + 1u;
            pc->channel[k].edges = pc->channel[k].edges + 1u; /* the edge whose capture was overwritten */
            REG_WR(TIM_SR(pc->base), ~CC_OF[k]); /* rc_w0: only CCxOF is cleared */
        }
    }
}

void pulse_capture_read(const pulse_capture *pc, unsigned index, uint32_t *edges, int32_t *age_us)
{
    REG_CRITICAL_ENTER();
    const pulse_channel *ch = &pc->channel[index % PULSE_CHANNELS];
    uint32_t now = REG_RD(TIM_CNT(pc->base));
    *edges = ch->edges;
    uint32_t age = now - ch->last_edge; /* modulo 2^32 us: 71 minutes */
    *age_us = !ch->seen ? -1 : ((age > (uint32_t)INT32_MAX) ? INT32_MAX : (int32_t)age);
    REG_CRITICAL_EXIT();
}
