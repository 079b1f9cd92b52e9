/* CiA 303-3 indicator patterns: see co_leds.h. */
#include "co_leds.h"

co_led_pattern co_leds_run_pattern(co_nmt_state state)
{
    switch (state) {
    case CO_NMT_PRE_OPERATIONAL: return CO_LED_BLINKING;
    case CO_NMT_STOPPED: return CO_LED_SINGLE_FLASH;
    case CO_NMT_OPERATIONAL: return CO_LED_ON;
    case CO_NMT_INITIALISING:
    default: return CO_LED_OFF;
    }
}

co_led_pattern co_leds_err_pattern(const co_leds_inputs *inputs)
{
    if (inputs->bus_off) {
        return CO_LED_ON;
    }
    if (inputs->sync_error) {
        return CO_LED_TRIPLE_FLASH;
    }
    if (inputs->heartbeat_lost) {
        return CO_LED_DOUBLE_FLASH;
    }
    return inputs->warning ? CO_LED_SINGLE_FLASH : CO_LED_OFF;
}

bool co_led_lit(co_led_pattern pattern, uint32_t time_ms)
{
    uint32_t flashes = 0;
    switch (pattern) {
    case CO_LED_OFF: return false;
    case CO_LED_ON: return true;
    case CO_LED_BLINKING: return (time_ms % 400u) < 200u;
    case CO_LED_SINGLE_FLASH: flashes = 1u; break;
    case CO_LED_DOUBLE_FLASH: flashes = 2u; break;
    case CO_LED_TRIPLE_FLASH: flashes = 3u; break;
    default: return false;
    }
    /* n flashes of 200 ms, 200 ms apart, then 1000 ms off */
    uint32_t period = flashes * 400u - 200u + 1000u;
    uint32_t t = time_ms % period;
    return (t < flashes * 400u - 200u) && ((t % 400u) < 200u);
}
