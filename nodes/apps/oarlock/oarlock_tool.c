/*
 * orac-oarlock-process: the oarlock node's signal chain (oarlock_channel.h) on
 * text, for checking it against the numpy reference on shared vectors and for
 * offline processing of recorded bridge codes.
 *
 *   orac-oarlock-process --c0 V --c1 V_PER_N --c2 V_PER_N2 [--calibrated-max N] [--lsb V]
 *                        [--period-us US] [--cutoff HZ] [--range-min N] [--range-max N]
 *                        [--tare-window SAMPLES] [--tare-max-offset N] [--tare-max-variation N]
 *                        [--tare-at INDEX]... < codes > force,volts,status,tare_state,c0
 *
 * stdin: one bridge code per line (record index 0, 1, ...); "-" = no reading;
 * blank and '#' lines skipped. --tare-at starts a tare at that record (up to 64).
 * stdout: per record "force_n,volts,status,tare_state,c0_v", %.17g.
 * Exit: 0 ok (the configuration may still be refused: every status then has
 * not_calibrated), 1 malformed input line, 2 bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oarlock_channel.h"

#define PROGRAM "orac-oarlock-process"
#define TARES_MAX 64

enum { C0, C1, C2, CAL_MAX, LSB, PERIOD, CUTOFF, RANGE_MIN, RANGE_MAX, WINDOW, MAX_OFFSET, MAX_VARIATION, NAMES };

static int parse_double(const char *text, double *value)
{
    char *end = NULL;
    errno = 0;
    *value = strtod(text, &end);
    return ((errno == 0) && (end != text) && (*end == '\0')) ? 0 : -1;
}

int main(int argc, char **argv)
{
    static const char *const names[NAMES] = {"--c0",        "--c1",        "--c2",        "--calibrated-max",
                                             "--lsb",       "--period-us", "--cutoff",    "--range-min",
                                             "--range-max", "--tare-window", "--tare-max-offset",
                                             "--tare-max-variation"};
    double values[NAMES] = {0.0, 1e-3, 0.0, 800.0, 2.5 / 8388608.0, 10000.0, 40.0, -500.0, 2500.0, 50.0, 100.0, 20.0};
    long tare_at[TARES_MAX];
    int tares = 0;
    for (int i = 1; i < argc; i += 2) {
        if ((strcmp(argv[i], "--help") == 0) || (strcmp(argv[i], "-h") == 0)) {
            printf("usage: " PROGRAM " --c0 V --c1 V_PER_N --c2 V_PER_N2 [options] < codes (see the source header)\n");
            return 0;
        }
        double value = 0.0;
        if ((i + 1 >= argc) || (parse_double(argv[i + 1], &value) != 0)) {
            fprintf(stderr, PROGRAM ": %s needs a number\n", argv[i]);
            return 2;
        }
        if (strcmp(argv[i], "--tare-at") == 0) {
            if ((tares >= TARES_MAX) || (value < 0.0)) {
                fprintf(stderr, PROGRAM ": at most %d --tare-at, each >= 0\n", TARES_MAX);
                return 2;
            }
            tare_at[tares++] = (long)value;
            continue;
        }
        int which = -1;
        for (int k = 0; k < NAMES; k++) {
            which = (strcmp(argv[i], names[k]) == 0) ? k : which;
        }
        if (which < 0) {
            fprintf(stderr, PROGRAM ": unknown argument '%s'\n", argv[i]);
            return 2;
        }
        values[which] = value;
    }
    oarlock_settings settings = {
        .calibration = {values[C0], values[C1], values[C2], values[CAL_MAX]},
        .bridge_lsb_v = values[LSB],
        .sample_period_s = values[PERIOD] * 1e-6,
        .adc_samples_per_sync = 1,
        .cutoff_hz = values[CUTOFF],
        .force_min_n = values[RANGE_MIN],
        .force_max_n = values[RANGE_MAX],
        .tare_window_samples = (uint32_t)values[WINDOW],
        .tare_max_offset_n = values[MAX_OFFSET],
        .tare_max_variation_n = values[MAX_VARIATION],
    };
    static oarlock_channel channel;
    if (oarlock_channel_configure(&channel, &settings) != OARLOCK_OK) {
        fprintf(stderr, PROGRAM ": configuration refused (calibration or settings); samples flagged not_calibrated\n");
    }
    char line[256];
    unsigned long line_number = 0;
    long index = 0;
    while (fgets(line, sizeof line, stdin) != NULL) {
        line_number++;
        line[strcspn(line, "\r\n")] = '\0';
        if ((line[0] == '\0') || (line[0] == '#')) {
            continue;
        }
        int32_t code = 0;
        oarlock_input input = {&code, 0u, false, 0};
        if (strcmp(line, "-") != 0) {
            char *end = NULL;
            errno = 0;
            long value = strtol(line, &end, 10);
            if ((errno != 0) || (end == line) || (*end != '\0') || (value < INT32_MIN) || (value > INT32_MAX)) {
                fprintf(stderr, PROGRAM ": stdin:%lu: not an integer code: '%s'\n", line_number, line);
                return 1;
            }
            code = (int32_t)value;
            input.bridge_count = 1u;
        }
        for (int t = 0; t < tares; t++) {
            if (tare_at[t] == index) {
                (void)oarlock_channel_tare(&channel);
            }
        }
        oarlock_output out;
        oarlock_channel_sample(&channel, &input, &out);
        printf("%.17g,%.17g,%u,%u,%.17g\n", out.pin_force_n, out.volts, (unsigned)out.status,
               (unsigned)out.tare_state, channel.settings.calibration.c0_v);
        index++;
    }
    return 0;
}
