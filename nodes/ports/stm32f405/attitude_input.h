/*
 * The attitude sensors of the oarangle and boat board images as the app's
 * raw-code source (core/co_app.h): one LSM303AGR per cluster, each on its
 * own I2C bus (the part's addresses are fixed). Oarangle: cluster 0 the loom
 * (oar, I2C3, cabled), cluster 1 the rigger (I2C1, on the board): the record
 * is oar mag x y z, oar acc x y z, rig mag x y z, rig acc x y z, the app's
 * stimulus columns. Boat (`pulses` set): one cluster (I2C1), the record
 * acc x y z and the impeller pulses latched at the SYNC, the boat's columns.
 *
 * Read in the app's SYNC (the main loop, right after the SYNC's reception;
 * ~0.5 ms per cluster at 400 kHz). A cluster that is absent (failed init or
 * a failed read: NACK, bus error, timeout; the I2C flags cleared by
 * i2c_master) makes the record absent, so the app flags sensor_absent; it is
 * probed again (lsm303agr_init) every ATTITUDE_PROBE_SAMPLES records, so a
 * re-plugged cable comes back within a second at 100 Hz.
 */
#ifndef ORAC_ATTITUDE_INPUT_H
#define ORAC_ATTITUDE_INPUT_H

#include <stdint.h>

#include "co_app.h"
#include "lsm303agr.h"

#define ATTITUDE_CLUSTERS 2u
#define ATTITUDE_PROBE_SAMPLES 100u

typedef struct attitude_input {
    lsm303agr sensor[ATTITUDE_CLUSTERS];
    uint8_t clusters;
    const volatile int32_t *pulses; /* boat: the pulse count latched at SYNC (NULL: oarangle) */
    uint16_t probe_in[ATTITUDE_CLUSTERS]; /* records until an absent cluster is probed again */
    uint32_t samples;        /* records asked for */
    uint32_t absent_samples; /* of which absent */
    uint32_t probes;         /* re-probes of absent clusters */
} attitude_input;

/* Probe each cluster on its bus (set up by i2c_init). Returns how many answered; -1 for a bad argument. */
int attitude_input_init(attitude_input *in, i2c_bus *const bus[], uint8_t clusters);
/* This SYNC's axes into values[0..6 * clusters) (per cluster mag x y z, acc x y z): 6 * clusters, or 0
 * when a cluster is absent. */
/* The boat's record: set in->pulses after init. */
int attitude_input_read(attitude_input *in, int32_t values[CO_APP_VALUES_MAX]);
/* The app's source on `in`: the oarangle's record (attitude_input_read), or with `pulses` the boat's
 * (acc x y z, pulses; 0 when the cluster is absent). */
co_app_source attitude_input_source(attitude_input *in);

#endif /* ORAC_ATTITUDE_INPUT_H */
