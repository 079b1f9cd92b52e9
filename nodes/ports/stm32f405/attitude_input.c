/* The attitude clusters as the app's raw-code source: see attitude_input.h. */
#include "attitude_input.h"

#include <stddef.h>
#include <string.h>

int attitude_input_init(attitude_input *in, i2c_bus *const bus[], uint8_t clusters)
{
    if ((in == NULL) || (bus == NULL) || (clusters < 1u) || (clusters > ATTITUDE_CLUSTERS)) {
        return -1;
    }
    memset(in, 0, sizeof *in);
    in->clusters = clusters;
    int answered = 0;
    for (uint8_t k = 0; k < clusters; k++) {
        answered += (lsm303agr_init(&in->sensor[k], bus[k]) == LSM303AGR_OK) ? 1 : 0;
        in->probe_in[k] = ATTITUDE_PROBE_SAMPLES;
    }
    return answered;
}

int attitude_input_read(attitude_input *in, int32_t values[CO_APP_VALUES_MAX])
{
    in->samples++;
    bool complete = true;
    for (uint8_t k = 0; k < in->clusters; k++) {
        lsm303agr *sensor = &in->sensor[k];
        if (!sensor->present) {
            if (--in->probe_in[k] == 0u) {
                in->probe_in[k] = ATTITUDE_PROBE_SAMPLES;
                in->probes++;
                (void)lsm303agr_init(sensor, sensor->bus);
            }
        }
        int16_t mag[3] = {0};
        int16_t acc[3] = {0};
        if (!sensor->present || (lsm303agr_read(sensor, mag, acc) != LSM303AGR_OK)) {
            complete = false;
            continue;
        }
        for (unsigned i = 0; i < 3u; i++) {
            values[6u * k + i] = mag[i];
            values[6u * k + 3u + i] = acc[i];
        }
    }
    if (!complete) {
        in->absent_samples++;
        return 0;
    }
    return 6 * (int)in->clusters;
}

static int source_next(void *context, int32_t values[CO_APP_VALUES_MAX])
{
    attitude_input *in = context;
    if (in->pulses == NULL) {
        return attitude_input_read(in, values);
    }
    int32_t axes[CO_APP_VALUES_MAX];
    if (attitude_input_read(in, axes) != 6) {
        return 0;
    }
    values[0] = axes[3]; /* the accelerometer's x y z */
    values[1] = axes[4];
    values[2] = axes[5];
    values[3] = *in->pulses; /* impeller pulses since start, latched at the SYNC */
    return 4;
}

co_app_source attitude_input_source(attitude_input *in)
{
    co_app_source source = {.context = in, .next = source_next, .codes = NULL};
    return source;
}
