/*
 * ORAC estimators: beat-to-beat (R-R) interval and heart rate from one pulse per beat.
 *
 * Input per SYNC: the receiver's cumulative beat count and the age of the
 * latest beat at this SYNC (µs; negative before the first beat). The beat's
 * instant is sample_index × T − age (nominal period T, DESIGN.md §3), so an
 * interval is resolved to the receiver's µs timestamp, not to the 10 ms SYNC.
 *
 * Plausibility (each rule rejects the interval and flags it):
 *  - outside [minimum_interval_s, maximum_interval_s] (default 0.25-2 s,
 *    240-30 beats/min);
 *  - changed by more than maximum_change (fraction, default 0.3) from the last
 *    accepted interval — an extra beat (noise, a T wave counted twice) splits
 *    an interval into two short ones, a missed beat doubles one;
 *  - more than one new beat in one sample (two beats < T apart).
 * A too-short interval keeps the previous beat as the reference (the new beat
 * is taken as the artefact); a too-long one moves the reference to the new
 * beat (a beat was missed). After 3 consecutive rejections by the change rule
 * alone the next plausible interval is accepted: the rate really changed.
 * No beat for beat_timeout_s flags a timeout (strap contact lost); the rate
 * is then stale.
 * Memory: sizeof(hb_state) ≈ 80 bytes, no heap. Cost per sample: O(1).
 */
#ifndef ORAC_HEART_BEAT_H
#define ORAC_HEART_BEAT_H

#include <stdbool.h>
#include <stdint.h>

enum hb_result {
    HB_OK = 0,
    HB_ERR_ARGUMENT = -1
};

#define HB_NO_BEAT_YET (1u << 0)      /* nothing accepted yet: interval and rate are not measurements */
#define HB_REJECTED (1u << 1)         /* a beat at this sample gave an implausible interval */
#define HB_NEW_BEAT (1u << 2)         /* a beat was accepted at this sample */
#define HB_TIMEOUT (1u << 3)          /* no beat for longer than the timeout */

typedef struct hb_settings {
    double minimum_interval_s;
    double maximum_interval_s;
    double maximum_change;
    double beat_timeout_s;
    uint32_t sample_period_us;
} hb_settings;

typedef struct hb_output {
    double interval_s;     /* last accepted R-R interval (0 before the first) */
    double rate_per_min;   /* 60 / interval_s */
    uint32_t accepted;
    uint32_t rejected;
    unsigned flags;
} hb_output;

typedef struct hb_state {
    hb_settings settings;
    bool configured;
    int64_t sample_index;
    int32_t last_count;
    bool counting;           /* last_count is valid */
    bool have_reference;
    int64_t reference_us;    /* instant of the reference beat */
    int64_t last_beat_us;    /* instant of the latest beat seen (accepted or not) */
    double interval_s;
    uint32_t accepted;
    uint32_t rejected;
    uint32_t change_rejections; /* consecutive */
} hb_state;

/* Check and copy the settings, reset. HB_OK or HB_ERR_ARGUMENT. */
int hb_configure(hb_state *state, const hb_settings *settings);

void hb_reset(hb_state *state);

/* One SYNC: cumulative beat count and the latest beat's age (µs, < 0 = none yet). */
void hb_update(hb_state *state, int32_t beat_count, int32_t last_beat_age_us, hb_output *output);

#endif /* ORAC_HEART_BEAT_H */
