/*
 * orac-attitude-tool: the oar attitude estimator (core/estimators/attitude.h) on text vectors,
 * for the numpy reference tests and the benchmark (orac bench attitude).
 *
 *   orac-attitude-tool [--base-weight W] [--constant C] [--fresh] [--starboard] [--qmethod]
 *
 * stdin: one sample per line, 12 numbers: loom magnetometer xyz, loom accelerometer xyz, rigger
 * magnetometer xyz, rigger accelerometer xyz (calibrated, any consistent units).
 * stdout: per line, 16 numbers: the rotation A (loom in rigger, row-major, 9), the accelerometer
 * weight, the residual (rad), reset (0/1), sweep, tilt, feather (rad), status (0 ok, negative
 * att_result code, the other columns then 0).
 * --fresh resets the estimator before every line (independent samples: TRIAD start then two OLAE
 * steps); otherwise each line is the next sample of one sequence.
 * --filter QS,QF,QT,SM,SA,RX,RY,RZ,T runs the recursive filter (att_filter_update) instead, with jerk densities
 * QS, QF, QT about the pin, the shaft and the tilt axis,
 * noise SM (magnetometer) and SA (accelerometer), lever arm (RX, RY, RZ) m and sample period T s; the
 * static settings above give its start and reported weight.
 * --qmethod runs the baseline instead: Davenport's q-method (the Wahba optimum, 4×4 symmetric
 * eigenproblem by cyclic Jacobi) with the same weights; the benchmark compares their
 * instructions per update under callgrind.
 * Vector, quaternion and matrix operations are the estimator's own (estimators/orac_math.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "estimators/attitude.h"
#include "estimators/orac_math.h"

/* Largest-eigenvalue eigenvector of a symmetric 4×4 matrix (cyclic Jacobi, to float precision). */
static void jacobi_largest(float k[4][4], float vector[4])
{
    float v[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    for (int sweep = 0; sweep < 12; sweep++) {
        float off = 0.0f;
        for (int p = 0; p < 4; p++) {
            for (int q = p + 1; q < 4; q++) {
                off += k[p][q] * k[p][q];
            }
        }
        if (off < 1e-14f) {
            break;
        }
        for (int p = 0; p < 4; p++) {
            for (int q = p + 1; q < 4; q++) {
                if (fabsf(k[p][q]) < 1e-12f) {
                    continue;
                }
                float theta = (k[q][q] - k[p][p]) / (2.0f * k[p][q]);
                float t = ((theta >= 0.0f) ? 1.0f : -1.0f) / (fabsf(theta) + sqrtf(theta * theta + 1.0f));
                float c = 1.0f / sqrtf(t * t + 1.0f), s = t * c;
                for (int r = 0; r < 4; r++) { /* K ← Jᵀ K J */
                    float kp = k[r][p], kq = k[r][q];
                    k[r][p] = c * kp - s * kq;
                    k[r][q] = s * kp + c * kq;
                }
                for (int r = 0; r < 4; r++) {
                    float kp = k[p][r], kq = k[q][r];
                    k[p][r] = c * kp - s * kq;
                    k[q][r] = s * kp + c * kq;
                }
                for (int r = 0; r < 4; r++) {
                    float vp = v[r][p], vq = v[r][q];
                    v[r][p] = c * vp - s * vq;
                    v[r][q] = s * vp + c * vq;
                }
            }
        }
    }
    int best = 0;
    for (int i = 1; i < 4; i++) {
        if (k[i][i] > k[best][best]) {
            best = i;
        }
    }
    for (int i = 0; i < 4; i++) {
        vector[i] = v[i][best];
    }
}

/* Davenport q-method: A maximising Σ w Rᵀ A r. Quaternion [w x y z] of A (R = A r). */
/* noinline: callgrind counts it as one function (orac bench attitude) */
__attribute__((noinline)) static int qmethod(const att_settings *settings, const att_observation *o, float rotation[3][3], float *weight_out)
{
    const om_vec3 raw[2][2] = {{o->magnetometer_rigger, o->magnetometer_loom},
                               {o->accelerometer_rigger, o->accelerometer_loom}};
    float w[2] = {1.0f, att_accelerometer_weight(om_vec3_norm(raw[1][1]), om_vec3_norm(raw[1][0]),
                                                 settings->accelerometer_weight_constant,
                                                 settings->accelerometer_base_weight)};
    om_mat3 bm = {{{0}}};
    for (int i = 0; i < 2; i++) {
        float nR = om_vec3_norm(raw[i][0]), nr = om_vec3_norm(raw[i][1]);
        if (!(nR > 0.0f) || !(nr > 0.0f)) {
            return ATT_ERR_DEGENERATE;
        }
        om_vec3 R = om_vec3_divide(raw[i][0], nR), r = om_vec3_divide(raw[i][1], nr);
        bm = om_mat3_add(bm, om_mat3_outer(om_vec3_scale(R, w[i]), r)); /* B = Σ w R rᵀ */
    }
    float(*b)[3] = bm.array;
    float sigma = b[0][0] + b[1][1] + b[2][2];
    float z[3] = {b[1][2] - b[2][1], b[2][0] - b[0][2], b[0][1] - b[1][0]};
    float k[4][4];
    k[0][0] = sigma;
    for (int i = 0; i < 3; i++) {
        k[0][i + 1] = z[i];
        k[i + 1][0] = z[i];
        for (int j = 0; j < 3; j++) {
            k[i + 1][j + 1] = b[i][j] + b[j][i] - ((i == j) ? sigma : 0.0f);
        }
    }
    float q[4];
    jacobi_largest(k, q);
    /* K's eigenvector is the quaternion of Aᵀ in the [w, v] convention of Shuster's q-method
     * (attitude matrix maps reference to body); here A maps loom to rigger, B = Σ w R rᵀ, so the
     * optimal A's quaternion is [q0, −q1, −q2, −q3]. */
    om_mat3_store(om_quat_to_mat3(om_quat_make(q[0], -q[1], -q[2], -q[3])), rotation);
    *weight_out = w[1];
    return ATT_OK;
}

int main(int argc, char **argv)
{
    att_settings settings = {.accelerometer_base_weight = 1.0f, .accelerometer_weight_constant = 0.0f};
    int fresh = 0, starboard = 0, baseline = 0, filtered = 0, print_lever = 0;
    att_filter_settings fs = {0};
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--base-weight") == 0) && (i + 1 < argc)) {
            settings.accelerometer_base_weight = strtof(argv[++i], NULL);
        } else if ((strcmp(argv[i], "--constant") == 0) && (i + 1 < argc)) {
            settings.accelerometer_weight_constant = strtof(argv[++i], NULL);
        } else if (strcmp(argv[i], "--fresh") == 0) {
            fresh = 1;
        } else if (strcmp(argv[i], "--starboard") == 0) {
            starboard = 1;
        } else if ((strcmp(argv[i], "--filter") == 0) && (i + 1 < argc)) {
            filtered = 1;
            int got = sscanf(argv[++i], "%g,%g,%g,%g,%g,%g,%g,%g,%g,%g,%g,%g", &fs.jerk_density[ATT_AXIS_SWEEP],
                             &fs.jerk_density[ATT_AXIS_FEATHER], &fs.jerk_density[ATT_AXIS_TILT],
                             &fs.magnetometer_noise, &fs.accelerometer_noise, &fs.lever_arm[0], &fs.lever_arm[1],
                             &fs.lever_arm[2], &fs.sample_period_s, &fs.lever_arm_sigma[0], &fs.lever_arm_sigma[1],
                             &fs.lever_arm_sigma[2]);
            if ((got != 9) && (got != 12)) {
                fprintf(stderr, "orac-attitude-tool: --filter QS,QF,QT,SM,SA,RX,RY,RZ,T[,SX,SY,SZ]\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--print-lever") == 0) {
            print_lever = 1;
        } else if (strcmp(argv[i], "--qmethod") == 0) {
            baseline = 1;
        } else {
            fprintf(stderr, "usage: orac-attitude-tool [--base-weight W] [--constant C] [--fresh] [--starboard] "
                            "[--filter QS,QF,QT,SM,SA,RX,RY,RZ,T[,SX,SY,SZ]] [--print-lever] [--qmethod] < vectors\n");
            return 2;
        }
    }
    att_estimator estimator = {{1.0f, 0.0f, 0.0f, 0.0f}, false};
    static att_filter filter;
    att_filter_reset(&filter);
    char line[1024];
    unsigned long number = 0;
    while (fgets(line, sizeof line, stdin) != NULL) {
        number++;
        float v[12];
        char *cursor = line;
        int count = 0;
        for (; count < 12; count++) {
            char *end = NULL;
            v[count] = strtof(cursor, &end);
            if (end == cursor) {
                break;
            }
            cursor = end;
        }
        if (count != 12) {
            fprintf(stderr, "orac-attitude-tool: line %lu: expected 12 numbers, found %d\n", number, count);
            return 1;
        }
        att_observation o;
        o.magnetometer_loom = om_vec3_load(&v[0]);
        o.accelerometer_loom = om_vec3_load(&v[3]);
        o.magnetometer_rigger = om_vec3_load(&v[6]);
        o.accelerometer_rigger = om_vec3_load(&v[9]);
        att_estimate e;
        memset(&e, 0, sizeof e);
        int status;
        if (filtered) {
            status = att_filter_update(&filter, &fs, &settings, &o, &e);
        } else if (baseline) {
            status = qmethod(&settings, &o, e.rotation, &e.accelerometer_weight);
        } else {
            if (fresh) {
                att_reset(&estimator);
            }
            status = att_update(&estimator, &settings, &o, &e);
        }
        float sweep = 0.0f, tilt = 0.0f, feather = 0.0f;
        if (status == ATT_OK) {
            att_angles(e.rotation, starboard != 0, &sweep, &tilt, &feather);
        } else {
            memset(&e, 0, sizeof e);
        }
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                printf("%.9g ", (double)e.rotation[i][j]);
            }
        }
        printf("%.9g %.9g %d %.9g %.9g %.9g ", (double)e.accelerometer_weight, (double)e.residual_rad,
               e.reset ? 1 : 0, (double)sweep, (double)tilt, (double)feather);
        if (print_lever) { /* the filter's lever arm (configured + estimated correction), m */
            for (int i = 0; i < 3; i++) {
                printf("%.9g ", (double)(fs.lever_arm[i] + filter.lever_arm_correction[i]));
            }
        }
        printf("%d\n", status);
    }
    return 0;
}
