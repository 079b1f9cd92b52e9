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


def run_lagged(z: np.ndarray, omega: float, zeta: float, q: float, r: float, dt: float) -> np.ndarray:
    """The seat node's lag-1 output: row k is the smoothed estimate of sample k-1 given z[0..k]
    (row 0 the initial state), by the RTS step x(k-1|k) = x(k-1|k-1) + P(k-1|k-1) Phi^T P(k|k-1)^-1
    (x(k|k) - x(k|k-1)) with an explicit inverse (the node uses the equivalent inverse-free form)."""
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
        x = x_prior + kgain[:, 0] * (z[k] - x_prior[0])
        ikh = eye - kgain @ h
        p = ikh @ p_prior @ ikh.T + r * (kgain @ kgain.T)
        c = p_prev @ phi.T @ np.linalg.inv(p_prior)
        out[k] = x_prev + c @ (x - x_prior)
    return out
