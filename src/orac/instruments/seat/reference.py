"""numpy/scipy reference of the seat node's Kalman differentiator (thesis 5.2.2).

State x = [d, v, a, alpha]; continuous model (eq. 5.27)
    d' = v, v' = a, a' = alpha, alpha' = -wn^2 a - 2 zeta wn alpha + w,
measurement z = C x + v_k with C = [1 0 0 0] (eq. 5.29). Discretised by zero-order
hold at the nominal period T (eq. 5.28): Phi = expm(A T), and the discrete process
noise Qd = Q * integral_0^T expm(A s) B B^T expm(A^T s) ds by Van Loan's method, Q being
the spectral density of w. Joseph-form covariance update, as the node does.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


def continuous_model(omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    a = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, -omega**2, -2 * zeta * omega]], dtype=float)
    b = np.array([[0.0], [0.0], [0.0], [1.0]])
    return a, b


def discretise(omega: float, zeta: float, q: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Phi and Qd by Van Loan: expm([[-A, B Q B^T], [0, A^T]] T)."""
    a, b = continuous_model(omega, zeta)
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = q * (b @ b.T)
    m[n:, n:] = a.T
    e = scipy.linalg.expm(m * dt)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    return phi, 0.5 * (qd + qd.T)


def run(z: np.ndarray, omega: float, zeta: float, q: float, r: float, dt: float,
        p0: np.ndarray | None = None) -> np.ndarray:
    """Filter positions ``z``; returns an (N, 4) array of [d, v, a, alpha] estimates."""
    phi, qd = discretise(omega, zeta, q, dt)
    h = np.array([[1.0, 0.0, 0.0, 0.0]])
    x = np.array([z[0], 0.0, 0.0, 0.0])
    p = np.diag([r, 1.0, 10.0, 100.0]) if p0 is None else p0.copy()
    out = np.empty((len(z), 4))
    eye = np.eye(4)
    out[0] = x  # the first sample initialises the state and is reported as it is (as on the node)
    for k in range(1, len(z)):
        zk = z[k]
        x = phi @ x
        p = phi @ p @ phi.T + qd
        s = float((h @ p @ h.T)[0, 0]) + r
        kgain = (p @ h.T) / s
        x = x + kgain[:, 0] * (zk - x[0])
        ikh = eye - kgain @ h
        p = ikh @ p @ ikh.T + r * (kgain @ kgain.T)  # Joseph form: stays symmetric positive definite
        out[k] = x
    return out


LATCH_MODULUS_US = 1 << 31  # the latch counter as the stimulus holds it (int32)
LATCH_ALPHA = 0.01  # the grid tracker's gains (alpha-beta, critically damped: beta = alpha^2 / (2 - alpha))
LATCH_GUARD = 0.25  # an interval further than this fraction of T from nominal (a lost SYNC, a stall) restarts it


def latch_offsets(latch_us: np.ndarray, dt: float, alpha: float = LATCH_ALPHA,
                  guard: float = LATCH_GUARD) -> np.ndarray:
    """Seconds by which each sample was taken after the SYNC grid, from the node's latched SYNC times
    (DESIGN section 3: a SYNC waits behind a frame, 0-135 us): the latched intervals' deviations from the
    nominal period are summed (d_k = L_k - L_0 - k T, which also grows with the crystals' ppm), an alpha-beta
    tracker follows d's level and slope (the grid: a constant delay and the clock drift), and the offset of
    sample k is d_k minus the tracker's prediction. Zero at the first sample and after a restart."""
    beta = alpha * alpha / (2.0 - alpha)
    t_us = dt * 1e6
    out = np.zeros(len(latch_us))
    d = level = slope = 0.0
    started = False
    for k in range(1, len(latch_us)):
        interval = float((int(latch_us[k]) - int(latch_us[k - 1])) % LATCH_MODULUS_US)
        if abs(interval - t_us) > guard * t_us:
            d = level = slope = 0.0
            started = False
            continue
        d += interval - t_us
        if not started:
            level, slope, started = d, 0.0, True
            continue
        predicted = level + slope
        residual = d - predicted
        level = predicted + alpha * residual
        slope += beta * residual
        out[k] = residual * 1e-6
    return out


def run_lagged(z: np.ndarray, omega: float, zeta: float, q: float, r: float, dt: float,
               offsets: np.ndarray | None = None) -> np.ndarray:
    """The seat node's lag-1 output: row k is the smoothed estimate of sample k-1 given z[0..k]
    (row 0 the initial state), by the RTS step x(k-1|k) = x(k-1|k-1) + P(k-1|k-1) Phi^T P(k|k-1)^-1
    (x(k|k) - x(k|k-1)) with an explicit inverse (the node uses the equivalent inverse-free form).

    ``offsets`` (s, :func:`latch_offsets`): each sample was taken that long after its grid instant, so the
    reading is moved back to the grid with the predicted motion, z - v- e - a- e^2/2, before it is used."""
    phi, qd = discretise(omega, zeta, q, dt)
    h = np.array([[1.0, 0.0, 0.0, 0.0]])
    x = np.array([z[0], 0.0, 0.0, 0.0])
    p = np.diag([r, 1.0, 10.0, 100.0])
    out = np.empty((len(z), 4))
    out[0] = x
    eye = np.eye(4)
    for k in range(1, len(z)):
        x_prev, p_prev = x, p
        x_prior = phi @ x
        p_prior = phi @ p @ phi.T + qd
        s = float(p_prior[0, 0]) + r
        kgain = (p_prior @ h.T) / s
        zk = z[k]
        if offsets is not None:
            e = float(offsets[k])
            zk = zk - x_prior[1] * e - 0.5 * x_prior[2] * e * e
        x = x_prior + kgain[:, 0] * (zk - x_prior[0])
        ikh = eye - kgain @ h
        p = ikh @ p_prior @ ikh.T + r * (kgain @ kgain.T)
        c = p_prev @ phi.T @ np.linalg.inv(p_prior)
        out[k] = x_prev + c @ (x - x_prior)
    return out
