/*
 * CiA 303-3 indicator states for the green RUN and red ERR LEDs, portable
 * (the port switches the pins). Periods: blinking 200 ms on / 200 ms off;
 * single, double, triple flash: 200 ms flashes 200 ms apart, then 1000 ms off.
 *   RUN: PRE-OPERATIONAL blinking, STOPPED single flash, OPERATIONAL on,
 *        initialising off.
 *   ERR: off no error; single flash warning limit reached (an error counter
 *        at or above 96, or error passive); double flash error control event
 *        (a consumed heartbeat lost); triple flash SYNC error (0x1006
 *        timeout); on bus-off.
 * Time passes in as an argument.
 */
#ifndef ORAC_CO_LEDS_H
#define ORAC_CO_LEDS_H

#include <stdbool.h>
#include <stdint.h>

#include "co_nmt.h"

typedef enum co_led_pattern {
    CO_LED_OFF = 0,
    CO_LED_ON,
    CO_LED_BLINKING,
    CO_LED_SINGLE_FLASH,
    CO_LED_DOUBLE_FLASH,
    CO_LED_TRIPLE_FLASH
} co_led_pattern;

typedef struct co_leds_inputs {
    co_nmt_state state;
    bool warning;        /* error warning or error passive */
    bool heartbeat_lost; /* EMCY condition CO_EMCY_HEARTBEAT active */
    bool sync_error;     /* EMCY condition CO_EMCY_SYNC_TIMEOUT active */
    bool bus_off;
} co_leds_inputs;

co_led_pattern co_leds_run_pattern(co_nmt_state state);
co_led_pattern co_leds_err_pattern(const co_leds_inputs *inputs);
/* Whether a LED showing `pattern` is lit at `time_ms` (patterns restart every 1600/2000/... ms). */
bool co_led_lit(co_led_pattern pattern, uint32_t time_ms);

#endif /* ORAC_CO_LEDS_H */
