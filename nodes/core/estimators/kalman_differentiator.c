#include "kalman_differentiator.h"

#include <string.h>

#define N KD_STATES
#define MAX_EXP 8
#define TAYLOR_DEGREE 18

static double absolute(double v) { return (v < 0.0) ? -v : v; }

static bool finite(double v) { return (v == v) && (v - v == 0.0); }

static void multiply(int n, const double *a, const double *b, double *out)
{
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            double sum = 0.0;
            for (int k = 0; k < n; k++) {
                sum += a[(i * n) + k] * b[(k * n) + j];
            }
            out[(i * n) + j] = sum;
        }
    }
}

void kd_matrix_exponential(int n, const double *m, double *result)
{
    double scaled[MAX_EXP * MAX_EXP];
    double term[MAX_EXP * MAX_EXP];
    double product[MAX_EXP * MAX_EXP];
    /* ‖M‖₁ (largest column sum) decides how often to halve before the series */
    double norm = 0.0;
    for (int j = 0; j < n; j++) {
        double column = 0.0;
        for (int i = 0; i < n; i++) {
            column += absolute(m[(i * n) + j]);
        }
        norm = (column > norm) ? column : norm;
    }
    int squarings = 0;
    double scale = 1.0;
    while ((norm * scale > 0.5) && (squarings < 64)) {
        scale *= 0.5;
        squarings++;
    }
    for (int i = 0; i < n * n; i++) {
        scaled[i] = m[i] * scale;
        term[i] = (i % (n + 1) == 0) ? 1.0 : 0.0; /* identity */
        result[i] = term[i];
    }
    for (int k = 1; k <= TAYLOR_DEGREE; k++) {
        multiply(n, term, scaled, product);
        for (int i = 0; i < n * n; i++) {
            term[i] = product[i] / (double)k;
            result[i] += term[i];
        }
    }
    for (int s = 0; s < squarings; s++) {
        multiply(n, result, result, product);
        memcpy(result, product, sizeof(double) * (size_t)(n * n));
    }
}


static const double P0_diagonal[N] = {0.0 /* R, set at use */, 1.0, 10.0, 100.0};

/* One covariance step of the filter (eq. 5.28-5.29): P (posterior k−1) → P⁻ → P
 * (posterior k); writes the gain K and innovation variance S. Joseph form
 * P = (I − KC) P⁻ (I − KC)ᵀ + K R Kᵀ: the short form (I − KC)P⁻ is
 * algebraically equal only for the optimal K and, in finite precision, loses
 * symmetry and positive definiteness when R is tiny against P⁻ (R = 1e-9 m²
 * here): the Joseph form is a sum of two positive semi-definite terms and
 * stays a valid covariance. */
/* Pointer-to-row parameters, not double M[N][N]: arm-none-eabi-gcc 12 at -Os mis-sizes the
 * array-parameter access bounds after inlining and reports a false -Wstringop-overflow. */
static void covariance_step(double (*Phi)[N], double (*Qd)[N], double R, double (*Pk)[N], double *K,
                            double *S_out)
{
    double PhiP[N][N];
    double P[N][N];
    multiply(N, &Phi[0][0], &Pk[0][0], &PhiP[0][0]);
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double sum = Qd[i][j];
            for (int k = 0; k < N; k++) {
                sum += PhiP[i][k] * Phi[j][k];
            }
            P[i][j] = sum;
        }
    }
    /* gain: with C = [1 0 0 0], C P⁻ Cᵀ = P⁻[0][0] and P⁻ Cᵀ = column 0 */
    double S = P[0][0] + R;
    for (int i = 0; i < N; i++) {
        K[i] = P[i][0] / S;
    }
    double IKC_P[N][N]; /* (I − KC) P⁻: row i minus K[i] × row 0 */
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            IKC_P[i][j] = P[i][j] - (K[i] * P[0][j]);
        }
    }
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            /* (A (I − KC)ᵀ)[i][j] = A[i][j] − A[i][0] K[j] */
            Pk[i][j] = IKC_P[i][j] - (IKC_P[i][0] * K[j]) + (K[i] * R * K[j]);
        }
    }
    *S_out = S;
}

/* G = P Φᵀ Cᵀ / S: the lag-1 smoothing gain (Φᵀ Cᵀ is Φ's first row). */
static void smoothing_gain(double (*Phi)[N], double (*P)[N], double S, double *G)
{
    for (int i = 0; i < N; i++) {
        double sum = 0.0;
        for (int j = 0; j < N; j++) {
            sum += P[i][j] * Phi[0][j];
        }
        G[i] = sum / S;
    }
}

#define RICCATI_ITERATIONS_MAX 20000
#define RICCATI_TOLERANCE 1e-12

/* Iterate the Riccati recursion from P0 to its fixed point: K∞, G∞, S∞ (as float for the update). */
static int steady_state(kd_filter *filter)
{
    double P[N][N];
    double K[N] = {0.0, 0.0, 0.0, 0.0};
    double S = 0.0;
    memset(P, 0, sizeof P);
    for (int i = 0; i < N; i++) {
        P[i][i] = P0_diagonal[i];
    }
    P[0][0] = filter->R;
    bool converged = false;
    for (int iteration = 0; (iteration < RICCATI_ITERATIONS_MAX) && !converged; iteration++) {
        double K_new[N];
        covariance_step(filter->Phi, filter->Qd, filter->R, P, K_new, &S);
        double change = 0.0;
        double size = 0.0;
        for (int i = 0; i < N; i++) {
            change += absolute(K_new[i] - K[i]);
            size += absolute(K_new[i]);
            K[i] = K_new[i];
        }
        converged = (iteration > 0) && finite(size) && (change <= RICCATI_TOLERANCE * size);
    }
    if (!converged) {
        return KD_ERR_ARGUMENT;
    }
    double G[N];
    smoothing_gain(filter->Phi, P, S, G);
    for (int i = 0; i < N; i++) {
        filter->K_f[i] = (float)K[i];
        filter->G_f[i] = (float)G[i];
        for (int j = 0; j < N; j++) {
            filter->Phi_f[i][j] = (float)filter->Phi[i][j];
            filter->P[i][j] = P[i][j]; /* P∞, for diagnostics */
        }
    }
    filter->steady_innovation_variance_m2 = S;
    return KD_OK;
}

int kd_configure(kd_filter *filter, const kd_settings *settings)
{
    if ((filter == NULL) || (settings == NULL)) {
        return KD_ERR_ARGUMENT;
    }
    filter->configured = false;
    filter->initialised = false;
    double omega = settings->natural_frequency_rad_per_s;
    double zeta = settings->damping_ratio;
    double q = settings->process_noise_density;
    double r = settings->measurement_noise_m2;
    double t = settings->sample_period_s;
    if (!finite(omega) || !finite(zeta) || !finite(q) || !finite(r) || !finite(t) || (omega <= 0.0) ||
        (zeta < 0.0) || (q < 0.0) || (r <= 0.0) || (t <= 0.0)) {
        return KD_ERR_ARGUMENT;
    }
    /* eq. 5.27 */
    double A[N][N] = {
        {0.0, 1.0, 0.0, 0.0},
        {0.0, 0.0, 1.0, 0.0},
        {0.0, 0.0, 0.0, 1.0},
        {0.0, 0.0, -(omega * omega), -2.0 * zeta * omega},
    };
    /* Van Loan: M = [[−A, B Q Bᵀ], [0, Aᵀ]] T;  e^{M} = [[·, G12], [0, G22]];
     * Φ = G22ᵀ, Qd = Φ G12. B Q Bᵀ has the single element Q at (3,3). */
    double M[2 * N][2 * N];
    memset(M, 0, sizeof M);
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            M[i][j] = -A[i][j] * t;
            M[N + i][N + j] = A[j][i] * t;
        }
    }
    M[N - 1][2 * N - 1] = q * t;
    double G[2 * N][2 * N];
    kd_matrix_exponential(2 * N, &M[0][0], &G[0][0]);
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            filter->Phi[i][j] = G[N + j][N + i];
        }
    }
    double G12[N][N];
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            G12[i][j] = G[i][N + j];
        }
    }
    double Qd[N][N];
    multiply(N, &filter->Phi[0][0], &G12[0][0], &Qd[0][0]);
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            filter->Qd[i][j] = 0.5 * (Qd[i][j] + Qd[j][i]); /* exactly symmetric */
        }
    }
    filter->R = r;
    if (((settings->steady_state_gain != 0) && (settings->steady_state_gain != 1)) ||
        ((settings->smoother_lag != 0) && (settings->smoother_lag != 1))) {
        return KD_ERR_ARGUMENT;
    }
    filter->steady_state_gain = settings->steady_state_gain;
    filter->smoother_lag = settings->smoother_lag;
    if (filter->steady_state_gain != 0) {
        if (steady_state(filter) != KD_OK) {
            return KD_ERR_ARGUMENT;
        }
    }
    filter->configured = true;
    return KD_OK;
}

void kd_reset(kd_filter *filter)
{
    filter->initialised = false;
}

double kd_predicted_position(const kd_filter *filter)
{
    if (!filter->configured || !filter->initialised) {
        return 0.0;
    }
    double sum = 0.0;
    if (filter->steady_state_gain != 0) {
        for (int k = 0; k < N; k++) {
            sum += (double)(filter->Phi_f[0][k] * filter->x_f[k]);
        }
        return filter->origin_m + sum;
    }
    for (int k = 0; k < N; k++) {
        sum += filter->Phi[0][k] * filter->x[k];
    }
    return sum;
}

static void report(const kd_filter *filter, kd_estimate *estimate)
{
    if (filter->steady_state_gain != 0) {
        estimate->position_m = filter->origin_m + (double)filter->x_f[0];
        estimate->velocity_m_per_s = (double)filter->x_f[1];
        estimate->acceleration_m_per_s2 = (double)filter->x_f[2];
        estimate->jerk_m_per_s3 = (double)filter->x_f[3];
    } else {
        estimate->position_m = filter->x[0];
        estimate->velocity_m_per_s = filter->x[1];
        estimate->acceleration_m_per_s2 = filter->x[2];
        estimate->jerk_m_per_s3 = filter->x[3];
    }
    estimate->lagged_position_m = estimate->position_m;
    estimate->lagged_velocity_m_per_s = estimate->velocity_m_per_s;
    estimate->lagged_acceleration_m_per_s2 = estimate->acceleration_m_per_s2;
}

/* Steady-state mode: constant gains, float arithmetic. */
static void update_steady(kd_filter *filter, double z, double offset_s, kd_estimate *estimate)
{
    float x_prior[N];
    for (int i = 0; i < N; i++) {
        float sum = 0.0f;
        for (int k = 0; k < N; k++) {
            sum += filter->Phi_f[i][k] * filter->x_f[k];
        }
        x_prior[i] = sum;
    }
    /* the reading taken offset_s after the grid instant, moved back with the predicted motion */
    z -= ((double)x_prior[1] * offset_s) + (0.5 * (double)x_prior[2] * offset_s * offset_s);
    float innovation = (float)(z - filter->origin_m) - x_prior[0];
    float previous[N];
    for (int i = 0; i < N; i++) {
        previous[i] = filter->x_f[i];
        filter->x_f[i] = x_prior[i] + (filter->K_f[i] * innovation);
    }
    report(filter, estimate);
    if (filter->smoother_lag == 1) {
        estimate->lagged_position_m = filter->origin_m + (double)(previous[0] + (filter->G_f[0] * innovation));
        estimate->lagged_velocity_m_per_s = (double)(previous[1] + (filter->G_f[1] * innovation));
        estimate->lagged_acceleration_m_per_s2 = (double)(previous[2] + (filter->G_f[2] * innovation));
    }
    estimate->innovation_m = (double)innovation;
    estimate->innovation_variance_m2 = filter->steady_innovation_variance_m2;
}

void kd_update(kd_filter *filter, double z, kd_estimate *estimate)
{
    kd_update_offset(filter, z, 0.0, estimate);
}

void kd_update_offset(kd_filter *filter, double z, double offset_s, kd_estimate *estimate)
{
    memset(estimate, 0, sizeof *estimate);
    if (!filter->configured) {
        return;
    }
    if (!filter->initialised) {
        memset(filter->x, 0, sizeof filter->x);
        memset(filter->x_f, 0, sizeof filter->x_f);
        memset(filter->P, 0, sizeof filter->P);
        filter->x[0] = z;
        filter->origin_m = z;
        if (filter->steady_state_gain == 0) {
            for (int i = 0; i < N; i++) {
                filter->P[i][i] = P0_diagonal[i];
            }
            filter->P[0][0] = filter->R;
        }
        filter->initialised = true;
        report(filter, estimate);
        estimate->innovation_variance_m2 = filter->R;
        return;
    }
    if (filter->steady_state_gain != 0) {
        update_steady(filter, z, offset_s, estimate);
        return;
    }
    memcpy(filter->x_previous, filter->x, sizeof filter->x);
    memcpy(filter->P_previous, filter->P, sizeof filter->P);
    /* predict x⁻ = Φ x (the covariance in covariance_step) */
    double x[N];
    for (int i = 0; i < N; i++) {
        double sum = 0.0;
        for (int k = 0; k < N; k++) {
            sum += filter->Phi[i][k] * filter->x[k];
        }
        x[i] = sum;
    }
    double K[N];
    double S = 0.0;
    covariance_step(filter->Phi, filter->Qd, filter->R, filter->P, K, &S);
    /* the reading taken offset_s after the grid instant, moved back with the predicted motion */
    z -= (x[1] * offset_s) + (0.5 * x[2] * offset_s * offset_s);
    double innovation = z - x[0];
    for (int i = 0; i < N; i++) {
        filter->x[i] = x[i] + (K[i] * innovation);
    }
    report(filter, estimate);
    if (filter->smoother_lag == 1) {
        double G[N];
        smoothing_gain(filter->Phi, filter->P_previous, S, G);
        estimate->lagged_position_m = filter->x_previous[0] + (G[0] * innovation);
        estimate->lagged_velocity_m_per_s = filter->x_previous[1] + (G[1] * innovation);
        estimate->lagged_acceleration_m_per_s2 = filter->x_previous[2] + (G[2] * innovation);
    }
    estimate->innovation_m = innovation;
    estimate->innovation_variance_m2 = S;
}

void kd_latch_reset(kd_latch_tracker *tracker)
{
    memset(tracker, 0, sizeof *tracker);
}

double kd_latch_offset(kd_latch_tracker *tracker, uint32_t latch_us, double period_s)
{
    double period_us = period_s * 1e6;
    if (!tracker->have_last) {
        tracker->have_last = true;
        tracker->last_us = latch_us;
        return 0.0;
    }
    double interval = (double)((latch_us - tracker->last_us) & (KD_LATCH_MODULUS_US - 1u));
    tracker->last_us = latch_us;
    if (absolute(interval - period_us) > (KD_LATCH_GUARD * period_us)) {
        tracker->d_us = 0.0; /* a lost SYNC or a stall: the grid is found again */
        tracker->level_us = 0.0;
        tracker->slope_us = 0.0;
        tracker->started = false;
        return 0.0;
    }
    tracker->d_us += interval - period_us;
    if (!tracker->started) {
        tracker->level_us = tracker->d_us;
        tracker->slope_us = 0.0;
        tracker->started = true;
        return 0.0;
    }
    const double beta = (KD_LATCH_ALPHA * KD_LATCH_ALPHA) / (2.0 - KD_LATCH_ALPHA);
    double predicted = tracker->level_us + tracker->slope_us;
    double residual = tracker->d_us - predicted;
    tracker->level_us = predicted + (KD_LATCH_ALPHA * residual);
    tracker->slope_us += beta * residual;
    return residual * 1e-6;
}
