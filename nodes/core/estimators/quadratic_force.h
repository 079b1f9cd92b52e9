/*
 * ORAC estimators: oarlock pin force from the quadratic bridge calibration
 * (Williams 2001, §2.5-2.6, eq. 2.1-2.3), and the tare that re-measures its
 * zero-load offset (§2.5: "the offset value ... drifted slightly ... it can
 * be factored out by taking a reading from the sensor when no load is
 * applied").
 *
 * Calibration (eq. 2.1): V = C0 + C1 f + C2 f², V the amplified bridge
 * voltage, f the pin force. The force is the root of eq. 2.2 taken with the
 * positive square root (eq. 2.3),
 *
 *     f = (−C1 + √(C1² + 4 C2 (V − C0))) / (2 C2),
 *
 * evaluated in the algebraically equal, rationalised form
 *
 *     f = 2 (V − C0) / (C1 + √(C1² + 4 C2 (V − C0)))
 *
 * which has no 0/0 as C2 → 0 (it becomes (V − C0)/C1 exactly at C2 = 0) and
 * no cancellation between −C1 and the root for small |C2 (V − C0)|.
 * When C1² + 4 C2 (V − C0) < 0 (for C2 < 0: a voltage above the parabola's
 * vertex, which no force produces) there is no real root: QF_NO_ROOT.
 * The positive-root branch requires C1 > 0 (a bridge whose voltage rises with
 * force); calibrations with C1 <= 0 are refused by qf_check().
 *
 * Memory: sizeof(qf_calibration) = 4 doubles, sizeof(qf_tare) = 6 doubles +
 * 2 counters, no heap. Cost: one sqrt per sample.
 */
#ifndef ORAC_QUADRATIC_FORCE_H
#define ORAC_QUADRATIC_FORCE_H

#include <stdbool.h>
#include <stdint.h>

enum qf_result {
    QF_OK = 0,
    QF_EXTRAPOLATED = 1,    /* a valid force, but outside the calibrated range [0, calibrated_max_n] */
    QF_NO_ROOT = -1,        /* V lies beyond the quadratic's vertex: no force gives this voltage */
    QF_ERR_ARGUMENT = -2    /* NULL, NaN, or a calibration qf_check() refuses */
};

typedef struct qf_calibration {
    double c0_v;             /* offset: V at zero force */
    double c1_v_per_n;       /* linear term, > 0 */
    double c2_v_per_n2;      /* quadratic term, any sign */
    double calibrated_max_n; /* largest force of the calibration record (the fit's edge), > 0 */
} qf_calibration;

/*
 * QF_OK when the calibration is usable: all finite, C1 > 0, calibrated_max_n
 * > 0, and the response rising over the whole calibrated range (dV/df =
 * C1 + 2 C2 f > 0 for 0 <= f <= calibrated_max_n), i.e. the positive root is
 * the branch the calibration was fitted on. Else QF_ERR_ARGUMENT.
 */
int qf_check(const qf_calibration *calibration);

/*
 * Pin force for bridge voltage volts by eq. 2.3 (positive root). Sets *force_n
 * and returns QF_OK, or QF_EXTRAPOLATED when the force is outside
 * [0, calibrated_max_n] (small negative forces are normal around zero load;
 * the caller decides what range is valid); QF_NO_ROOT (no real root) or
 * QF_ERR_ARGUMENT (NULL or NaN input) leave *force_n = 0.
 * Does not call qf_check(): check the calibration once when it is configured.
 */
int qf_force(const qf_calibration *calibration, double volts, double *force_n);

/* dV/df at force f: the bridge's sensitivity there, V/N. */
double qf_sensitivity(const qf_calibration *calibration, double force_n);

/*
 * Tare: averages the bridge voltage over a window of samples with no load on
 * the oar and makes the mean the new C0. A window is refused when the oar is
 * loaded: when the force read with the present calibration ever leaves
 * ±max_offset_n (an offset change that large is a load, or a broken bridge),
 * or when it moves by more than max_variation_n peak to peak within the window
 * (someone is handling the oar). The thresholds are in newtons because the
 * person setting them thinks in force, not volts.
 */
enum qf_tare_state {
    QF_TARE_IDLE = 0,          /* never run since reset */
    QF_TARE_RUNNING = 1,       /* collecting the window */
    QF_TARE_DONE = 2,          /* the last tare succeeded; C0 was replaced */
    QF_TARE_REFUSED_LOADED = 3,/* the last tare was refused: the oar was loaded */
    QF_TARE_REFUSED_SENSOR = 4,/* the last tare was refused: a sample was missing, saturated or had no root */
    QF_TARE_REFUSED_SETTINGS = 5 /* window length 0, or thresholds not positive */
};

typedef struct qf_tare {
    uint32_t window_samples;   /* samples to average */
    uint32_t count;            /* samples so far */
    double max_offset_n;
    double max_variation_n;
    double sum_v;
    double min_force_n;
    double max_force_n;
    double last_change_v;      /* new C0 − old C0 of the last successful tare */
    uint8_t state;             /* enum qf_tare_state */
} qf_tare;

/* Start a tare window. Sets state RUNNING, or REFUSED_SETTINGS (returned) for bad settings. */
int qf_tare_start(qf_tare *tare, uint32_t window_samples, double max_offset_n, double max_variation_n);

/*
 * Feed one sample to a RUNNING tare: volts and whether the reading is usable
 * (not missing, not saturated). Updates calibration->c0_v when the window
 * completes unloaded. Returns the new state (RUNNING while collecting).
 */
int qf_tare_sample(qf_tare *tare, qf_calibration *calibration, double volts, bool usable);

#endif /* ORAC_QUADRATIC_FORCE_H */
