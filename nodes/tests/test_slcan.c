/*
 * The emulator port's SLCAN parser (nodes/ports/stm32f405/slcan.c) with ORAC's receive-stamp extension, and
 * the estimate of the bridge's clock that carries a stamp into the image's timer (line_clock.c), against
 * simulated truth: a constant offset, a random transit per line with a known minimum, lines that waited
 * behind others, a drifting bridge clock, and both clocks wrapping.
 */
#include <math.h>
#include <string.h>

#include "line_clock.h"
#include "slcan.h"
#include "test.h"

static slcan_event feed_line(slcan_parser *parser, const char *text, co_frame *frame, char reply[8])
{
    slcan_event event = SLCAN_NONE;
    for (const char *p = text; *p != '\0'; p++) {
        event = slcan_feed(parser, *p, frame, reply);
        if ((event != SLCAN_NONE) && (p[1] != '\0')) {
            return SLCAN_NONE; /* the line ended early: not what the test meant */
        }
    }
    return event;
}

static void test_frames_with_and_without_a_stamp(void)
{
    slcan_parser parser;
    slcan_init(&parser);
    co_frame frame;
    char reply[8];
    /* as before: no stamp */
    CHECK_EQ(feed_line(&parser, "t60584000100000000000\r", &frame, reply), SLCAN_FRAME);
    CHECK(!parser.stamped);
    CHECK_EQ(frame.id, 0x605);
    CHECK_EQ(frame.length, 8);
    CHECK_EQ(frame.data[0], 0x40);
    /* a SYNC with counter 1 received at 1234567 us */
    CHECK_EQ(feed_line(&parser, "t08010100" "12D687\r", &frame, reply), SLCAN_FRAME);
    CHECK(parser.stamped);
    CHECK_EQ(parser.stamp_us, 1234567);
    CHECK_EQ(frame.id, 0x080);
    CHECK_EQ(frame.length, 1);
    CHECK_EQ(frame.data[0], 0x01);
    /* the longest: 8 data bytes and a stamp (35 characters with the \r), and an empty frame with one */
    CHECK_EQ(feed_line(&parser, "t7FF81122334455667788FFFFFFFF\r", &frame, reply), SLCAN_FRAME);
    CHECK(parser.stamped);
    CHECK_EQ(parser.stamp_us, 0xFFFFFFFFu);
    CHECK_EQ(frame.data[7], 0x88);
    CHECK_EQ(feed_line(&parser, "t0800abcdef01\r", &frame, reply), SLCAN_FRAME);
    CHECK(parser.stamped);
    CHECK_EQ(parser.stamp_us, 0xABCDEF01u);
    CHECK_EQ(frame.length, 0);
    /* a line without a stamp after one with: not stamped */
    CHECK_EQ(feed_line(&parser, "t0800\r", &frame, reply), SLCAN_FRAME);
    CHECK(!parser.stamped);
}

static void test_malformed_stamps_are_rejected(void)
{
    static const char *const bad[] = {
        "t080101" "1234567\r",   /* 7 digits */
        "t080101" "123456789\r", /* 9 */
        "t080101" "1\r",         /* 1 */
        "t080101" "1234567G\r",  /* not hex */
        "t080101" "-1234567\r",
        "t080101" "1234 567\r",
        "z1234567\r", /* a clock line: 7 digits, 9, none, not hex */
        "z123456789\r",
        "z\r",
        "z0000000x\r",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        slcan_parser parser;
        slcan_init(&parser);
        co_frame frame;
        char reply[8];
        slcan_event event = feed_line(&parser, bad[i], &frame, reply);
        if (event != SLCAN_REJECTED) {
            fprintf(stderr, "accepted: %s\n", bad[i]);
        }
        CHECK_EQ(event, SLCAN_REJECTED);
        CHECK(strcmp(reply, "\a") == 0);
        /* and the line after it is taken */
        CHECK_EQ(feed_line(&parser, "t0801020000000A\r", &frame, reply), SLCAN_FRAME);
        CHECK_EQ(parser.stamp_us, 10);
    }
}

static void test_clock_lines(void)
{
    slcan_parser parser;
    slcan_init(&parser);
    co_frame frame;
    char reply[8];
    CHECK(slcan_line_starts(&parser, 'z'));
    CHECK_EQ(slcan_feed(&parser, 'z', &frame, reply), SLCAN_NONE);
    CHECK(!slcan_line_starts(&parser, '0')); /* the line goes on */
    CHECK_EQ(feed_line(&parser, "DEADBEEF\r", &frame, reply), SLCAN_CLOCK);
    CHECK_EQ(parser.stamp_us, 0xDEADBEEFu);
    CHECK(!slcan_line_starts(&parser, '\n')); /* the \n of \r\n starts nothing */
    CHECK(slcan_line_starts(&parser, 't'));
    /* the commands python-can's slcan interface sends are answered as before */
    CHECK_EQ(feed_line(&parser, "V\r", &frame, reply), SLCAN_REPLY);
    CHECK(strcmp(reply, "V0101\r") == 0);
}

/* --- the clock estimate against simulated truth --- */
static uint32_t rng = 12345u;
static uint32_t next_random(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

typedef struct truth {
    double bridge_us;      /* the bridge's clock (true time, us) */
    double rate;           /* local clock per bridge clock: 1 + drift */
    uint32_t local_origin; /* local clock at bridge 0 */
    uint32_t bridge_origin;
} truth;

static uint32_t local_at(const truth *t, double bridge_us) { return t->local_origin + (uint32_t)(int64_t)(bridge_us * t->rate); }
static uint32_t bridge_at(const truth *t, double bridge_us) { return t->bridge_origin + (uint32_t)(int64_t)bridge_us; }

/* Lines every 5-15 ms for `seconds`, transit MIN_TRANSIT + an exponential extra (mean MEAN_EXTRA); one in four
 * waited behind another line (2-5 ms more). Returns the worst stamp error (the stamp minus the true reception time in the
 * local clock, less the minimum transit) after the first `settle` lines; the spread is what the minimum has
 * not yet found. */
#define MIN_TRANSIT_US 300.0
#define MEAN_EXTRA_US 300.0
static double worst_stamp_error(truth *t, double seconds, int settle, double *most_negative)
{
    line_clock clock;
    line_clock_init(&clock);
    double worst = 0.0;
    *most_negative = 0.0;
    int n = 0;
    for (double at = 0.0; at < seconds * 1e6; at += 5000.0 + (double)(next_random() % 10000u), n++) {
        double extra = -MEAN_EXTRA_US * log(((double)(next_random() % 1000000u) + 0.5) / 1e6); /* exponential */
        if ((next_random() % 4u) == 0u) {
            extra += 2000.0 + (double)(next_random() % 3000u);
        }
        uint32_t first_char = local_at(t, at + MIN_TRANSIT_US + extra);
        uint32_t back = line_clock_sample(&clock, first_char, bridge_at(t, at));
        uint32_t stamp = first_char - back;
        double error = (double)(int32_t)(stamp - local_at(t, at)) - MIN_TRANSIT_US;
        CHECK((int32_t)back >= 0); /* the stamp is never after the line's first character */
        if (n >= settle) {
            worst = (error > worst) ? error : worst;
            *most_negative = (error < *most_negative) ? error : *most_negative;
        }
    }
    return worst;
}

/* Lines before the stamps are judged: the chance that none of the 75 or so unqueued ones came within 25 us of the
 * minimum transit is exp(-75 * 25 / 300), 0.2 %. */
#define SETTLE 100

static void test_the_minimum_finds_the_offset(void)
{
    double negative = 0.0;
    /* no drift: after 50 lines every stamp within 25 us of the true reception plus the minimum transit */
    truth t = {.rate = 1.0, .local_origin = 0x12345678u, .bridge_origin = 0x9ABCDEF0u};
    double worst = worst_stamp_error(&t, 20.0, SETTLE, &negative);
    printf("no drift: worst stamp error %.1f us, most negative %.1f\n", worst, negative);
    CHECK(worst <= 25.0);
    CHECK(negative >= -1.0); /* never early by more than the rounding of the simulated clocks */
    /* both clocks wrap during the run (2^32 us is 71 minutes: start 5 s before) */
    t = (truth){.rate = 1.0, .local_origin = 0xFFFFFFFFu - 5000000u, .bridge_origin = 0xFFFFFFFFu - 3000000u};
    worst = worst_stamp_error(&t, 20.0, SETTLE, &negative);
    printf("wrapping: worst %.1f us, most negative %.1f\n", worst, negative);
    CHECK(worst <= 25.0);
    CHECK(negative >= -1.0);
    /* the bridge's clock 3 ppm slow (the offset rises: the estimate follows at 5 ppm) or 3 ppm fast (it falls:
     * the minimum follows at once), over 100 s */
    t = (truth){.rate = 1.0 + 3e-6, .local_origin = 1000u, .bridge_origin = 7u};
    worst = worst_stamp_error(&t, 100.0, SETTLE, &negative);
    printf("3 ppm rising: worst %.1f us, most negative %.1f\n", worst, negative);
    CHECK(worst <= 40.0);
    CHECK(negative >= -1.0);
    t = (truth){.rate = 1.0 - 3e-6, .local_origin = 1000u, .bridge_origin = 7u};
    worst = worst_stamp_error(&t, 100.0, SETTLE, &negative);
    printf("3 ppm falling: worst %.1f us, most negative %.1f\n", worst, negative);
    CHECK(worst <= 40.0);
    CHECK(negative >= -1.0);
}

static void test_a_late_line_does_not_move_the_estimate(void)
{
    line_clock clock;
    line_clock_init(&clock);
    CHECK_EQ(line_clock_sample(&clock, 10300u, 10000u), 0); /* the first sample: its own offset, 300 */
    CHECK_EQ(clock.offset_us, 300);
    CHECK_EQ(line_clock_sample(&clock, 25300u, 20000u), 5000); /* waited 5 ms behind another: stamped 5 ms back */
    CHECK_EQ(clock.offset_us, 300);
    CHECK_EQ(line_clock_sample(&clock, 30250u, 30000u), 0); /* a shorter transit: the estimate moves down */
    CHECK_EQ(clock.offset_us, 250);
    /* 1 s later the estimate has risen 5 us (5 ppm) */
    CHECK_EQ(line_clock_sample(&clock, 1030250u + 100u, 1030000u), 95);
    CHECK_EQ(clock.offset_us, 255);
}

static void test_settled_once_the_estimate_stops_falling(void)
{
    line_clock clock;
    line_clock_init(&clock);
    uint32_t local = 1000000u;
    static const uint32_t transits[] = {900u, 400u, 300u, 305u, 310u, 295u, 300u}; /* falls, then steady within 10 */
    for (size_t i = 0; i < sizeof transits / sizeof transits[0]; i++) {
        CHECK(!line_clock_settled(&clock));
        local += 5000u;
        (void)line_clock_sample(&clock, local + transits[i], local);
    }
    CHECK(line_clock_settled(&clock)); /* 7 samples, the last 4 within 10 us of the minimum */
    local += 5000u;
    (void)line_clock_sample(&clock, local + 250u, local); /* 45 us lower: not settled again until 4 more */
    CHECK(!line_clock_settled(&clock));
    for (int i = 0; i < 4; i++) {
        local += 5000u;
        (void)line_clock_sample(&clock, local + 2000u, local); /* late lines: steady */
    }
    CHECK(line_clock_settled(&clock));
}

int main(void)
{
    test_frames_with_and_without_a_stamp();
    test_malformed_stamps_are_rejected();
    test_clock_lines();
    test_the_minimum_finds_the_offset();
    test_a_late_line_does_not_move_the_estimate();
    test_settled_once_the_estimate_stops_falling();
    return test_result("test_slcan");
}
