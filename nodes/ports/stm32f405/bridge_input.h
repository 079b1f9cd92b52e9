/*
 * The bridge inputs of the oarlock and stretcher board images: one or two
 * ADS1220 (ads1220.h) taken at SYNC into the app's raw-code source
 * (core/co_app.h).
 *
 * Oarlock: one converter on one input (the bridge, AIN0-AIN1): column 0's
 * codes (the source's `codes`) are every conversion since the previous
 * SYNC, oldest first; next's value is the newest; with `sweep` set, the
 * sweep potentiometer's code (sweep_adc.h, started at the SYNC) follows it.
 * Stretcher: two converters, each cycling its multiplexer over three
 * half-bridges against the completion half-bridge on AIN3 (ch1-3 on the
 * first, ch4-6 on the second; ads1220_sequence): next gives the newest code
 * of each of the six channels. A channel without a code since the previous
 * SYNC (its converter absent, or silent) makes the record absent: the app
 * flags sensor_absent.
 *
 * Loss is never silent: codes the converters dropped (their queue full, or
 * more waiting than BRIDGE_CODES_MAX) and codes a SYNC latched over before
 * the app took them are counted (codes_dropped, overrun_samples) and raise
 * CO_APP_CONDITION_INPUT_OVERRUN (EMCY 0xFF00, info = the codes lost) on the
 * node; the first SYNC without loss clears it.
 */
#ifndef ORAC_BRIDGE_INPUT_H
#define ORAC_BRIDGE_INPUT_H

#include <stdbool.h>
#include <stdint.h>

#include "ads1220.h"
#include "co_app.h"
#include "sweep_adc.h"

#define BRIDGE_CHIPS 2u
#define BRIDGE_CODES_MAX 32u /* the oarlock's OARLOCK_ADC_SAMPLES_MAX */
#define BRIDGE_CHANNELS_MAX (BRIDGE_CHIPS * 3u)

typedef struct bridge_input {
    ads1220 *adc[BRIDGE_CHIPS];
    bool present[BRIDGE_CHIPS]; /* init succeeded: a converter answered */
    uint8_t chips;
    uint8_t inputs_per_chip; /* 1 (oarlock) or 3 (stretcher) */
    co_node *node;           /* raises the overrun EMCY (NULL: counted only); set after the app's init */
    sweep_adc *sweep;        /* the oarlock's sweep potentiometer (NULL: none); set after init */
    /* latched at SYNC (the CAN receive interrupt) */
    int32_t codes[BRIDGE_CODES_MAX]; /* one input: every code since the previous SYNC */
    uint32_t count;
    int32_t newest[BRIDGE_CHANNELS_MAX];
    uint32_t fresh; /* bit c: channel c converted since the previous SYNC */
    uint32_t lost;  /* codes lost since the app last took a record */
    uint32_t overruns_seen[BRIDGE_CHIPS];
    volatile bool latched;
    /* taken by the app (main loop) */
    int32_t taken[BRIDGE_CODES_MAX];
    uint32_t taken_count;
    bool flagged; /* the overrun EMCY is raised */
    /* counters */
    uint32_t samples;         /* records the app asked for */
    uint32_t absent_samples;  /* of which without a reading of every channel */
    uint32_t overrun_samples; /* of which with codes lost */
    uint32_t codes_dropped;   /* codes lost in all */
} bridge_input;

/* `present[k]`: whether converter k's init succeeded. Returns 0; -1 for a bad argument. */
int bridge_input_init(bridge_input *in, ads1220 *const adc[], const bool present[], uint8_t chips,
                      uint8_t inputs_per_chip);
/* At the SYNC, in the CAN receive interrupt: take the converters' queued codes. */
void bridge_input_latch(bridge_input *in);
/* The app's raw-code source on `in` (next, and codes for a single input). */
co_app_source bridge_input_source(bridge_input *in);

#endif /* ORAC_BRIDGE_INPUT_H */
