/*
 * orac-seat-filter: the seat's Kalman differentiator on text, for checking the
 * C filter against a reference implementation on shared vectors.
 *
 *   orac-seat-filter --omega W --zeta Z --q Q --r R --dt DT_SECONDS [--steady 0|1] [--lag 0|1] < positions > d,v,a
 *
 * --benchmark N: no input; N updates on a synthetic stroke, prints "ns_per_update,<value>"
 * (host CPU time by clock(); for comparing the gain modes, orac bench seat).
 * --steady 1 selects the steady-state-gain mode, --lag 1 adds three columns:
 * the lag-1 smoothed d,v,a of the previous line (see kalman_differentiator.h).
 * --latch 1: each line is "position,latch_us" (the node's µs counter latched at
 * that SYNC): the reading is moved back to the SYNC grid (kd_latch_offset,
 * kd_update_offset), as the seat node does.
 *
 * stdin: one position (metres) per line; blank lines and '#' lines skipped.
 * stdout: "d,v,a" per input line, %.17g. The first line initialises the
 * filter (d = z, v = a = 0, no measurement update; see kd_update()).
 * Exit: 0 ok, 1 malformed input line (message names the line), 2 bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

#include "estimators/kalman_differentiator.h"

#define PROGRAM "orac-seat-filter"

static void usage(FILE *out)
{
    fprintf(out, "usage: " PROGRAM " --omega RAD_PER_S --zeta Z --q Q --r R_M2 --dt SECONDS [--steady 0|1] [--lag 0|1] "
                 "[--latch 0|1] < positions\n");
}

static int parse_double(const char *text, double *value)
{
    char *end = NULL;
    errno = 0;
    *value = strtod(text, &end);
    return ((errno == 0) && (end != text) && (*end == '\0')) ? 0 : -1;
}

int main(int argc, char **argv)
{
    const char *names[9] = {"--omega", "--zeta", "--q", "--r", "--dt", "--steady", "--lag", "--benchmark", "--latch"};
    double values[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    bool given[9] = {false, false, false, false, false, true, true, true, true}; /* the last four are optional */
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--help") == 0) || (strcmp(argv[i], "-h") == 0)) {
            usage(stdout);
            return 0;
        }
        int which = -1;
        for (int k = 0; k < 9; k++) {
            if (strcmp(argv[i], names[k]) == 0) {
                which = k;
            }
        }
        if (which < 0) {
            fprintf(stderr, PROGRAM ": unknown argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
        if ((i + 1 >= argc) || (parse_double(argv[i + 1], &values[which]) != 0)) {
            fprintf(stderr, PROGRAM ": %s needs a number\n", names[which]);
            usage(stderr);
            return 2;
        }
        given[which] = true;
        i++;
    }
    for (int k = 0; k < 5; k++) {
        if (!given[k]) {
            fprintf(stderr, PROGRAM ": %s is required\n", names[k]);
            usage(stderr);
            return 2;
        }
    }
    kd_settings settings = {values[0], values[1], values[2], values[3], values[4], (int)values[5], (int)values[6]};
    static kd_filter filter;
    if (kd_configure(&filter, &settings) != KD_OK) {
        fprintf(stderr, PROGRAM ": invalid settings (need omega > 0, zeta >= 0, q >= 0, r > 0, dt > 0)\n");
        return 2;
    }
    if (values[7] > 0.0) {
        long n = (long)values[7];
        double sink = 0.0;
        clock_t start = clock();
        for (long k = 0; k < n; k++) {
            double t = (double)k * values[4];
            double z = floor((0.5 + (0.3 * sin(3.56 * t))) / 1e-4) * 1e-4;
            kd_estimate estimate;
            kd_update(&filter, z, &estimate);
            sink += estimate.lagged_acceleration_m_per_s2;
        }
        double seconds = (double)(clock() - start) / (double)CLOCKS_PER_SEC;
        printf("ns_per_update,%.1f\nchecksum,%.6g\n", 1e9 * seconds / (double)n, sink);
        return 0;
    }
    static kd_latch_tracker latch_tracker; /* zero: no latch seen yet */
    char line[256];
    unsigned long number = 0;
    while (fgets(line, sizeof line, stdin) != NULL) {
        number++;
        char *text = line;
        while ((*text == ' ') || (*text == '\t')) {
            text++;
        }
        if ((*text == '#') || (*text == '\n') || (*text == '\r') || (*text == '\0')) {
            continue;
        }
        char *end = NULL;
        errno = 0;
        double z = strtod(text, &end);
        double latch = 0.0;
        bool ok = (errno == 0) && (end != text) && (end != NULL);
        if (ok && (values[8] > 0.0)) {
            char *field = end;
            ok = (*field == ',');
            if (ok) {
                field++;
                latch = strtod(field, &end);
                ok = (errno == 0) && (end != field) && (latch >= 0.0) && (latch < 4294967296.0);
            }
        }
        while (ok && ((*end == ' ') || (*end == '\t') || (*end == '\r') || (*end == '\n'))) {
            end++;
        }
        if (!ok || (*end != '\0')) {
            fprintf(stderr, PROGRAM ": stdin:%lu: not %s: %s", number,
                    (values[8] > 0.0) ? "position,latch_us" : "a number", line);
            return 1;
        }
        kd_estimate estimate;
        if (values[8] > 0.0) {
            kd_update_offset(&filter, z, kd_latch_offset(&latch_tracker, (uint32_t)latch, values[4]), &estimate);
        } else {
            kd_update(&filter, z, &estimate);
        }
        if (settings.smoother_lag == 1) {
            printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", estimate.position_m, estimate.velocity_m_per_s,
                   estimate.acceleration_m_per_s2, estimate.lagged_position_m, estimate.lagged_velocity_m_per_s,
                   estimate.lagged_acceleration_m_per_s2);
        } else {
            printf("%.17g,%.17g,%.17g\n", estimate.position_m, estimate.velocity_m_per_s,
                   estimate.acceleration_m_per_s2);
        }
    }
    return 0;
}
