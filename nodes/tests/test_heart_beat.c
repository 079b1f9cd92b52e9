/*
 * The heart-rate node's beat-to-beat estimator: exact intervals from the
 * receiver's beat timestamps, and implausible intervals (an extra beat, a
 * missed beat, beats closer than one sample) rejected and flagged.
 */
#include <math.h>
#include <stdint.h>

#include "estimators/heart_beat.h"
#include "test.h"

#define PERIOD_US 10000

typedef struct beat_source {
    const double *beats_s;
    int count;
    int next;
} beat_source;

/* the stimulus the simulator writes: cumulative count and age of the latest beat at t = k T */
static void stimulus(beat_source *source, int64_t k, int32_t *count, int32_t *age_us)
{
    double t = (double)k * PERIOD_US * 1e-6;
    while ((source->next < source->count) && (source->beats_s[source->next] <= t)) {
        source->next++;
    }
    *count = source->next;
    *age_us = (source->next == 0) ? -1 : (int32_t)lround((t - source->beats_s[source->next - 1]) * 1e6);
}

static void run(const double *beats, int n, int samples, hb_output *last, unsigned *rejected_flags,
                unsigned *new_flags)
{
    hb_state state;
    hb_settings settings = {0.25, 2.0, 0.3, 3.0, PERIOD_US};
    CHECK(hb_configure(&state, &settings) == HB_OK);
    beat_source source = {beats, n, 0};
    *rejected_flags = 0;
    *new_flags = 0;
    for (int64_t k = 0; k < samples; k++) {
        int32_t count, age;
        stimulus(&source, k, &count, &age);
        hb_update(&state, count, age, last);
        *rejected_flags += (last->flags & HB_REJECTED) != 0u;
        *new_flags += (last->flags & HB_NEW_BEAT) != 0u;
    }
}

static void test_regular_beats(void)
{
    double beats[20];
    for (int i = 0; i < 20; i++) {
        beats[i] = 0.1234567 + (0.5 * i) + ((i % 2) ? 0.003 : 0.0); /* ±3 ms of variability */
    }
    hb_output out;
    unsigned rejected, accepted;
    run(beats, 20, 1000, &out, &rejected, &accepted);
    CHECK(rejected == 0u);
    CHECK(accepted == 19u);
    /* the last interval is 0.5 + 0.003 s, resolved to the µs of the receiver, not the 10 ms SYNC */
    CHECK(fabs(out.interval_s - 0.503) < 2e-6);
    CHECK(fabs(out.rate_per_min - (60.0 / 0.503)) < 1e-3);
    CHECK((out.flags & HB_NO_BEAT_YET) == 0u);
}

static void test_artefacts_rejected(void)
{
    /* 0.5 s beats; an extra beat at 3.2 s; the beat at 6.0 s missed */
    double beats[40];
    int n = 0;
    for (int i = 0; i < 30; i++) {
        double t = 0.05 + (0.5 * i);
        if (fabs(t - 6.05) < 1e-9) {
            continue;
        }
        beats[n++] = t;
        if (fabs(t - 3.05) < 1e-9) {
            beats[n++] = 3.2;
        }
    }
    hb_output out;
    unsigned rejected, accepted;
    run(beats, n, 1500, &out, &rejected, &accepted);
    printf("heart beat artefacts: %u rejected, %u accepted, last interval %.4f s\n", rejected, accepted,
           out.interval_s);
    CHECK(rejected == 2u); /* the extra beat's short interval, the doubled interval of the missed beat */
    CHECK(fabs(out.interval_s - 0.5) < 2e-6);
    CHECK(out.rejected == 2u);
}

static void test_timeout(void)
{
    double beats[3] = {0.1, 0.6, 1.1};
    hb_output out;
    unsigned rejected, accepted;
    run(beats, 3, 500, &out, &rejected, &accepted); /* 5 s: the strap went quiet at 1.1 s */
    CHECK((out.flags & HB_TIMEOUT) != 0u);
    CHECK(accepted == 2u);
}

int main(void)
{
    test_regular_beats();
    test_artefacts_rejected();
    test_timeout();
    return test_result("test_heart_beat");
}
