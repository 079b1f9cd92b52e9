/* The oarlock's and stretcher's bridge ADCs as the app's raw-code source: see bridge_input.h. */
#include "bridge_input.h"

#include <string.h>

#include "reg_access.h"

int bridge_input_init(bridge_input *in, ads1220 *const adc[], const bool present[], uint8_t chips,
                      uint8_t inputs_per_chip)
{
    if ((in == NULL) || (adc == NULL) || (present == NULL) || (chips < 1u) || (chips > BRIDGE_CHIPS) ||
        (inputs_per_chip < 1u) || ((uint32_t)chips * inputs_per_chip > BRIDGE_CHANNELS_MAX)) {
        return -1;
    }
    memset(in, 0, sizeof *in);
    in->chips = chips;
    in->inputs_per_chip = inputs_per_chip;
    for (uint8_t k = 0; k < chips; k++) {
        in->adc[k] = adc[k];
        in->present[k] = present[k] && (adc[k] != NULL);
        in->overruns_seen[k] = (adc[k] != NULL) ? adc[k]->overruns : 0u;
    }
    return 0;
}

void bridge_input_latch(bridge_input *in)
{
    int32_t codes[ADS1220_QUEUE];
    uint8_t inputs[ADS1220_QUEUE];
    uint32_t lost = 0;
    if (in->latched && (in->inputs_per_chip == 1u)) {
        lost += in->count; /* the previous SYNC's codes were not taken: replaced */
    }
    in->count = 0;
    in->fresh = 0;
    for (uint8_t k = 0; k < in->chips; k++) {
        if (!in->present[k]) {
            continue;
        }
        ads1220 *adc = in->adc[k];
        uint32_t capacity = (in->inputs_per_chip == 1u) ? BRIDGE_CODES_MAX : ADS1220_QUEUE;
        uint32_t n = ads1220_take_tagged(adc, codes, inputs, capacity);
        for (uint32_t i = 0; i < n; i++) {
            if (inputs[i] >= in->inputs_per_chip) {
                continue; /* not one of this board's inputs */
            }
            uint32_t channel = (uint32_t)k * in->inputs_per_chip + inputs[i];
            in->newest[channel] = codes[i];
            in->fresh |= 1u << channel;
        }
        if ((in->inputs_per_chip == 1u) && (k == 0u)) {
            memcpy(in->codes, codes, n * sizeof codes[0]);
            in->count = n;
        }
        uint32_t overruns = adc->overruns;
        lost += overruns - in->overruns_seen[k];
        in->overruns_seen[k] = overruns;
    }
    in->lost += lost;
    in->latched = true;
    if (in->sweep != NULL) {
        sweep_adc_start(in->sweep); /* the potentiometer at this SYNC */
    }
}

static int source_next(void *context, int32_t values[CO_APP_VALUES_MAX])
{
    bridge_input *in = context;
    uint32_t channels = (uint32_t)in->chips * in->inputs_per_chip;
    int32_t newest[BRIDGE_CHANNELS_MAX];
    REG_CRITICAL_ENTER();
    bool latched = in->latched;
    uint32_t fresh = in->fresh;
    uint32_t lost = in->lost;
    memcpy(newest, in->newest, sizeof newest);
    memcpy(in->taken, in->codes, in->count * sizeof in->codes[0]);
    in->taken_count = latched ? in->count : 0u;
    in->latched = false;
    in->lost = 0;
    REG_CRITICAL_EXIT();

    in->samples++;
    if (lost > 0u) {
        in->overrun_samples++;
        in->codes_dropped += lost;
        if ((in->node != NULL) && !in->flagged) {
            (void)co_node_emcy_raise(in->node, CO_APP_CONDITION_INPUT_OVERRUN, CO_APP_EMCY_CODE_INPUT_OVERRUN, lost);
        }
        in->flagged = true;
    } else if (in->flagged) {
        if (in->node != NULL) {
            (void)co_node_emcy_clear(in->node, CO_APP_CONDITION_INPUT_OVERRUN);
        }
        in->flagged = false;
    }
    uint32_t all = (1u << channels) - 1u;
    if (!latched || ((fresh & all) != all)) {
        in->absent_samples++;
        return 0;
    }
    memcpy(values, newest, channels * sizeof newest[0]);
    if ((in->sweep != NULL) && (channels == 1u) && sweep_adc_read(in->sweep, &values[1])) {
        return 2; /* bridge_code, sweep_code */
    }
    return (int)channels;
}

static uint32_t source_codes(void *context, uint8_t column, int32_t *codes, uint32_t capacity)
{
    bridge_input *in = context;
    if ((column != 0u) || (in->inputs_per_chip != 1u)) {
        return 0;
    }
    uint32_t n = in->taken_count;
    uint32_t first = 0;
    if (n > capacity) { /* keep the newest; the older ones are lost, and counted */
        first = n - capacity;
        in->codes_dropped += first;
        n = capacity;
    }
    memcpy(codes, &in->taken[first], n * sizeof codes[0]);
    in->taken_count = 0;
    return n;
}

co_app_source bridge_input_source(bridge_input *in)
{
    co_app_source source = {.context = in, .next = source_next,
                            .codes = (in->inputs_per_chip == 1u) ? source_codes : NULL};
    return source;
}
