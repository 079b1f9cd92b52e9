"""numpy reference of the stretcher node's estimate (thesis 3.7, eq. 3.20).

u = pinv(C) (V - o) by numpy.linalg.pinv (SVD), not the node's Cholesky of the
column-scaled normal matrix, so agreement checks the algebra; x = u1/u0, y = u2/u0
when |u0| > threshold. Directional choice (3.9.2): the push set, unless its normal
force is negative, then the pull set if its normal force is negative too (else the
smaller residual).
"""

from __future__ import annotations

import numpy as np


def solve(c: np.ndarray, v: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u (N, 4), rms residual (N,)) for voltages v (N, 6)."""
    d = np.atleast_2d(v) - offsets
    u = d @ np.linalg.pinv(c).T
    r = d - u @ c.T
    return u, np.sqrt(np.mean(r**2, axis=1))


def estimate(push: np.ndarray, pull: np.ndarray, v: np.ndarray, offsets: np.ndarray,
             threshold: float) -> dict[str, np.ndarray]:
    up, rp = solve(push, v, offsets)
    ul, rl = solve(pull, v, offsets)
    use_pull = (up[:, 0] < 0) & ((ul[:, 0] < 0) | (rl < rp))
    u = np.where(use_pull[:, None], ul, up)
    res = np.where(use_pull, rl, rp)
    valid = np.abs(u[:, 0]) > threshold
    with np.errstate(invalid="ignore", divide="ignore"):
        x = np.where(valid, u[:, 1] / u[:, 0], 0.0)
        y = np.where(valid, u[:, 2] / u[:, 0], 0.0)
    return {"normal": u[:, 0], "shear": u[:, 3], "x": x, "y": y, "residual": res, "pull": use_pull,
            "cof_valid": valid}
