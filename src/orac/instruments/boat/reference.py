"""numpy reference of the boat node's conditioning (nodes/core/estimators/boat_conditioning.c).

Surge acceleration with the static tilt removed (two cascaded first-order means
of the specific force, tau/2 each, running means until tau has passed; tilt =
atan2(mean f_x, mean f_z); a = f_x cos(tilt) - f_z sin(tilt)), and distance =
c x pulses since the first reading (thesis eq. 5.33). Used to turn simulator
stimulus into what the node sends, so the gateway's fusion can be tested
without a bus; the C node is checked against it end to end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ACC_LSB = 8 * 9.80665 / 65536


@dataclass(frozen=True)
class BoatNodeOutput:
    surge_acceleration_m_s2: np.ndarray
    distance_m: np.ndarray
    tilt_rad: np.ndarray
    accel_fault: np.ndarray  # bool
    impeller_stopped: np.ndarray  # bool


def run(acc_codes: np.ndarray, pulses: np.ndarray, impeller_m_per_pulse: float = 0.11, lsb: float = ACC_LSB,
        tilt_time_constant_s: float = 20.0, dt: float = 0.01, maximum_gap_s: float = 0.25,
        stuck_samples: int = 25, mounting_tilt_rad: float = 0.0,
        offsets: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> BoatNodeOutput:
    n = len(pulses)
    f = acc_codes.astype(float) * lsb - np.asarray(offsets)
    sx = sz = mx = mz = 0.0
    settled = 0.0
    tilt = mounting_tilt_rad
    a = np.zeros(n)
    tilts = np.zeros(n)
    fault = np.zeros(n, dtype=bool)
    stopped = np.zeros(n, dtype=bool)
    unchanged = 0
    since = 0
    seen = False
    for k in range(n):
        codes = acc_codes[k]
        rail = bool(np.any(np.abs(codes) >= 32767))
        unchanged = unchanged + 1 if k > 0 and np.array_equal(codes, acc_codes[k - 1]) else 0
        if rail or unchanged + 1 >= stuck_samples:
            fault[k] = True
        else:
            if tilt_time_constant_s > 0:
                settled += dt
                w = dt / min(settled, tilt_time_constant_s)
                w = min(2 * w, 1.0)
                sx += w * (f[k, 0] - sx)
                sz += w * (f[k, 2] - sz)
                mx += w * (sx - mx)
                mz += w * (sz - mz)
                tilt = float(np.arctan2(mx, mz))
            a[k] = f[k, 0] * np.cos(tilt) - f[k, 2] * np.sin(tilt)
        tilts[k] = tilt
        since += 1
        if k > 0 and pulses[k] > pulses[k - 1]:
            seen = True
            since = 0
        elif seen and since * dt > maximum_gap_s:
            stopped[k] = True
    distance = (pulses - pulses[0]).astype(float) * impeller_m_per_pulse
    return BoatNodeOutput(a, distance, tilts, fault, stopped)
