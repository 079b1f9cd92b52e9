/*
 * orac-stretcher-process: the stretcher node's signal chain (stretcher_channel.h)
 * on text, for checking it against the numpy reference on shared vectors.
 *
 *   orac-stretcher-process --push C,C,...(24) [--pull C,...(24)] [--offsets O,...(6)] [--lsb V]
 *                          [--period-us US] [--cutoff HZ] [--threshold N] [--range N] < codes
 *
 * Coefficients row by row: ch1 Cf Cx Cy Cs, ch2 ..., in the units of the loads
 * wanted out (SI on the node). Without --pull the push set serves both senses.
 * stdin: six comma-separated codes per line; "-" = no reading; '#' and blank
 * lines skipped. stdout: "normal,shear,x,y,residual_v,status" per record, %.17g.
 * stderr: the condition number of each set ("singular" when refused).
 * Exit: 0 ok, 1 malformed input line, 2 bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stretcher_channel.h"

#define PROGRAM "orac-stretcher-process"

static int parse_list(const char *text, double *values, int count)
{
    const char *p = text;
    for (int i = 0; i < count; i++) {
        char *end = NULL;
        errno = 0;
        values[i] = strtod(p, &end);
        if ((errno != 0) || (end == p)) {
            return -1;
        }
        if (i + 1 < count) {
            if (*end != ',') {
                return -1;
            }
            p = end + 1;
        } else if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    double push[24] = {0.0};
    double pull[24] = {0.0};
    bool have_push = false;
    bool have_pull = false;
    stretcher_settings settings = {.lsb_v = 10.0 / 8388608.0, .sample_period_s = 0.01, .cutoff_hz = 40.0,
                                   .cof_threshold_n = 100.0, .force_range_n = 3000.0};
    for (int i = 1; i < argc; i += 2) {
        if ((strcmp(argv[i], "--help") == 0) || (strcmp(argv[i], "-h") == 0)) {
            printf("usage: " PROGRAM " --push C,...(24) [--pull ...] [options] < codes (see the source header)\n");
            return 0;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, PROGRAM ": %s needs a value\n", argv[i]);
            return 2;
        }
        const char *v = argv[i + 1];
        double one = 0.0;
        int bad = 0;
        if (strcmp(argv[i], "--push") == 0) {
            bad = parse_list(v, push, 24);
            have_push = true;
        } else if (strcmp(argv[i], "--pull") == 0) {
            bad = parse_list(v, pull, 24);
            have_pull = true;
        } else if (strcmp(argv[i], "--offsets") == 0) {
            bad = parse_list(v, settings.offsets_v, SL_CHANNELS);
        } else if ((bad = parse_list(v, &one, 1)) == 0) {
            if (strcmp(argv[i], "--lsb") == 0) {
                settings.lsb_v = one;
            } else if (strcmp(argv[i], "--period-us") == 0) {
                settings.sample_period_s = one * 1e-6;
            } else if (strcmp(argv[i], "--cutoff") == 0) {
                settings.cutoff_hz = one;
            } else if (strcmp(argv[i], "--threshold") == 0) {
                settings.cof_threshold_n = one;
            } else if (strcmp(argv[i], "--range") == 0) {
                settings.force_range_n = one;
            } else {
                fprintf(stderr, PROGRAM ": unknown argument '%s'\n", argv[i]);
                return 2;
            }
        }
        if (bad != 0) {
            fprintf(stderr, PROGRAM ": %s: cannot read '%s'\n", argv[i], v);
            return 2;
        }
    }
    if (!have_push) {
        fprintf(stderr, PROGRAM ": --push is required\n");
        return 2;
    }
    for (int j = 0; j < SL_CHANNELS; j++) {
        for (int k = 0; k < SL_UNKNOWNS; k++) {
            settings.push.c[j][k] = push[j * SL_UNKNOWNS + k];
            settings.pull.c[j][k] = have_pull ? pull[j * SL_UNKNOWNS + k] : push[j * SL_UNKNOWNS + k];
        }
    }
    static stretcher_channel channel;
    int result = stretcher_channel_configure(&channel, &settings);
    fprintf(stderr, PROGRAM ": push set %s (condition %.6g), pull set %s (condition %.6g)%s\n",
            channel.push.ready ? "ready" : "singular", channel.push.condition,
            channel.pull.ready ? "ready" : "singular", channel.pull.condition,
            (result == STRETCHER_OK) ? "" : "; no usable set: samples flagged not_calibrated");
    char line[512];
    unsigned long line_number = 0;
    while (fgets(line, sizeof line, stdin) != NULL) {
        line_number++;
        line[strcspn(line, "\r\n")] = '\0';
        if ((line[0] == '\0') || (line[0] == '#')) {
            continue;
        }
        int32_t codes[SL_CHANNELS];
        bool present = strcmp(line, "-") != 0;
        if (present) {
            double values[SL_CHANNELS];
            if (parse_list(line, values, SL_CHANNELS) != 0) {
                fprintf(stderr, PROGRAM ": stdin:%lu: six comma-separated codes expected: '%s'\n", line_number, line);
                return 1;
            }
            for (int j = 0; j < SL_CHANNELS; j++) {
                codes[j] = (int32_t)values[j];
            }
        }
        stretcher_output out;
        stretcher_channel_sample(&channel, present ? codes : NULL, &out);
        printf("%.17g,%.17g,%.17g,%.17g,%.17g,%u\n", out.estimate.normal_force, out.estimate.shear_force,
               out.estimate.x, out.estimate.y, out.estimate.residual_rms_v, (unsigned)out.status);
    }
    return 0;
}
