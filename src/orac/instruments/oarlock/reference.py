"""numpy/scipy reference of the oarlock node's signal chain (thesis 2.3-2.6).

Anti-alias: scipy.signal.butter(2, fc / (fs / 2)) run by scipy.signal.lfilter from
the steady state of the first sample (lfilter_zi), as the node starts its filter.
Force: the textbook positive root of eq. 2.3, f = (-C1 + sqrt(C1^2 - 4 (C0 - V) C2)) / (2 C2),
and f = (V - C0) / C1 when C2 = 0 (the node evaluates the rationalised form instead,
so the two agree only to rounding: that is the check). Tare: the mean unfiltered
voltage over the window becomes C0, refused when the force read with the old
calibration leaves +-max_offset or moves more than max_variation peak to peak.
"""

from __future__ import annotations

import numpy as np
import scipy.signal


def antialias(volts: np.ndarray, sample_rate_hz: float, cutoff_hz: float) -> np.ndarray:
    if cutoff_hz == 0:
        return np.asarray(volts, dtype=float).copy()
    b, a = scipy.signal.butter(2, cutoff_hz / (sample_rate_hz / 2))
    zi = scipy.signal.lfilter_zi(b, a) * volts[0]
    out, _ = scipy.signal.lfilter(b, a, volts, zi=zi)
    return np.asarray(out)


def force(volts: np.ndarray, c0: float, c1: float, c2: float) -> np.ndarray:
    """Eq. 2.3 with the positive root; NaN where no real root exists."""
    v = np.asarray(volts, dtype=float)
    if c2 == 0:
        linear: np.ndarray = (v - c0) / c1
        return linear
    disc = c1**2 - 4 * (c0 - v) * c2
    with np.errstate(invalid="ignore"):
        out: np.ndarray = np.where(disc >= 0, (-c1 + np.sqrt(disc)) / (2 * c2), np.nan)
    return out


def tare(volts: np.ndarray, c0: float, c1: float, c2: float, max_offset_n: float,
         max_variation_n: float) -> tuple[bool, float]:
    """(accepted, new C0) for a window of unfiltered voltages."""
    f = force(volts, c0, c1, c2)
    if np.any(~np.isfinite(f)) or np.any(np.abs(f) > max_offset_n) or np.ptp(f) > max_variation_n:
        return False, c0
    return True, float(np.mean(volts))
