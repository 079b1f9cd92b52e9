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
    filter->configured = true;
    return KD_OK;
}

void kd_reset(kd_filter *filter)
{
    filter->initialised = false;
}

void kd_update(kd_filter *filter, double z, kd_estimate *estimate)
{
    memset(estimate, 0, sizeof *estimate);
    if (!filter->configured) {
        return;
    }
    if (!filter->initialised) {
        static const double P0_diagonal[N] = {0.0 /* R, set below */, 1.0, 10.0, 100.0};
        memset(filter->x, 0, sizeof filter->x);
        memset(filter->P, 0, sizeof filter->P);
        filter->x[0] = z;
        for (int i = 0; i < N; i++) {
            filter->P[i][i] = P0_diagonal[i];
        }
        filter->P[0][0] = filter->R;
        filter->initialised = true;
        estimate->position_m = z;
        estimate->innovation_variance_m2 = filter->R;
        return;
    }
    /* predict: x⁻ = Φ x,  P⁻ = Φ P Φᵀ + Qd */
    double x[N];
    double PhiP[N][N];
    double P[N][N];
    for (int i = 0; i < N; i++) {
        double sum = 0.0;
        for (int k = 0; k < N; k++) {
            sum += filter->Phi[i][k] * filter->x[k];
        }
        x[i] = sum;
    }
    multiply(N, &filter->Phi[0][0], &filter->P[0][0], &PhiP[0][0]);
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double sum = filter->Qd[i][j];
            for (int k = 0; k < N; k++) {
                sum += PhiP[i][k] * filter->Phi[j][k];
            }
            P[i][j] = sum;
        }
    }
    /* gain: with C = [1 0 0 0], C P⁻ Cᵀ = P⁻[0][0] and P⁻ Cᵀ = column 0 */
    double S = P[0][0] + filter->R;
    double innovation = z - x[0];
    double K[N];
    for (int i = 0; i < N; i++) {
        K[i] = P[i][0] / S;
        filter->x[i] = x[i] + (K[i] * innovation);
    }
    /* Joseph form P = (I − KC) P⁻ (I − KC)ᵀ + K R Kᵀ. The short form (I − KC)P⁻
     * is algebraically equal only for the optimal K and, in finite precision,
     * loses symmetry and positive definiteness when R is tiny against P⁻
     * (R = 1e-9 m² here): the Joseph form is a sum of two positive
     * semi-definite terms and stays a valid covariance. */
    double IKC_P[N][N]; /* (I − KC) P⁻: row i minus K[i] × row 0 */
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            IKC_P[i][j] = P[i][j] - (K[i] * P[0][j]);
        }
    }
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            /* (A (I − KC)ᵀ)[i][j] = A[i][j] − A[i][0] K[j] */
            filter->P[i][j] = IKC_P[i][j] - (IKC_P[i][0] * K[j]) + (K[i] * filter->R * K[j]);
        }
    }
    estimate->position_m = filter->x[0];
    estimate->velocity_m_per_s = filter->x[1];
    estimate->acceleration_m_per_s2 = filter->x[2];
    estimate->jerk_m_per_s3 = filter->x[3];
    estimate->innovation_m = innovation;
    estimate->innovation_variance_m2 = S;
}
