/* The seat app for the host, emulator and board mains (core/co_app.h): the encoder count, optionally the node's
 * microsecond counter latched at that SYNC (the simulator's sync_latch_us; a board's source gives none). */
#include <stdbool.h>
#include <stddef.h>

#include "co_app.h"
#include "seat_app.h"

#define STIMULUS_HELP                                                                                                  \
    "  --stimulus FILE   encoder stimulus: '#' comments, a header with column 'encoder_counts' (and\n"                 \
    "                    optionally 'sync_latch_us', the node's us counter latched at that SYNC),\n"                   \
    "                    then one record per SYNC received while OPERATIONAL\n"                                        \
    "  --nv FILE         non-volatile storage file for 0x1010/0x1011 (none: store refused)\n"

typedef struct slot {
    seat_app app;
    co_app_source source;
    int32_t latch_us;
    bool have_latch;
} slot;

static int read_encoder(void *context, int32_t *counts)
{
    slot *self = context;
    int32_t values[CO_APP_VALUES_MAX];
    int count = co_app_source_read(&self->source, values, 1);
    self->have_latch = count >= 2;
    if (count < 1) {
        return SEAT_INPUT_ABSENT;
    }
    *counts = values[0];
    if (self->have_latch) {
        self->latch_us = values[1];
    }
    return SEAT_INPUT_OK;
}

/* The simulated node's latch is the stimulus's (the host's own clock is not the simulated bus's: the stimulus
 * is indexed by SYNC, and a sandbox may run slower than real time). */
static int read_latch(void *context, co_time_us rx_time_us, uint32_t *latch_us)
{
    const slot *self = context;
    (void)rx_time_us;
    if (!self->have_latch) {
        return SEAT_INPUT_ABSENT;
    }
    *latch_us = (uint32_t)self->latch_us;
    return SEAT_INPUT_OK;
}

static int start(slot *self, const co_port *port, uint8_t node_id)
{
    seat_inputs inputs = {.context = self, .read_encoder = read_encoder, .read_latch = read_latch};
    return seat_app_init(&self->app, port, &inputs, node_id);
}

CO_APP_DESCRIPTOR(co_app_seat, OD_SEAT_APP_FIELDS, 1, slot, start, seat_app, "samples without reading|||",
                  STIMULUS_HELP);
