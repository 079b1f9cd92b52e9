"""Boat-motion fusion against simulated truth (thesis 5.3.3-5.3.4): impeller + accelerometer.

Nodes' outputs come from the numpy references (tests/motion/harness.py); the
same chain through the C nodes on vcan0 is tests/integration/test_motion_end_to_end.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from orac.gateway import fusion
from orac.instruments.seat import reference as kd
from tests.motion import harness as h

SETTLE = 200  # samples (2 s): the filter starts from v = 0


@pytest.fixture(scope="module")
def course() -> h.Prepared:
    """A steady 2000 m (about 410 s at 34 spm) in still water."""
    return h.prepare(seconds=410.0, seed=11)


def test_speed_and_distance_over_2000_m(course: h.Prepared) -> None:
    p = course
    v_true, d_true = p.truth["boat_velocity_m_s"], p.truth["boat_distance_m"]
    proc = fusion.processor_for(h.config(), record_history=True)
    assert proc is not None
    out = fusion.replay(p.records, proc)
    idx, v = h.stream(out, "velocity", proc.lag_samples)
    ok = idx >= SETTLE
    fused_v = h.rms(v[ok] - v_true[idx[ok]])
    idx_d, d = h.stream(out, "distance_water", proc.lag_samples)
    span = d_true[idx_d[-1]] - d_true[idx_d[0]]
    fused_d = 100 * ((d[-1] - d[0]) - span) / span
    smoothed = fusion.smooth(proc)
    smooth_v = h.rms(smoothed[SETTLE:, fusion.V] - v_true[SETTLE:])
    # single-sensor estimates: the impeller alone through the seat's differentiator (the thesis's
    # filter on its distance), the accelerometer alone integrated from the true speed at 2 s
    imp = kd.run(p.boat.distance_m, 3.5, 0.1, 10.0, p.impeller_m_per_pulse**2 / 12, p.dt)
    imp_v = h.rms(imp[SETTLE:, 1] - v_true[SETTLE:])
    imp_d = 100 * ((p.boat.distance_m[-1] - p.boat.distance_m[0]) - (d_true[-1] - d_true[0])) / (d_true[-1] - d_true[0])
    a = p.boat.surge_acceleration_m_s2
    v_acc = v_true[SETTLE] + np.concatenate([[0.0], np.cumsum(a[SETTLE + 1:]) * p.dt])
    acc_v = h.rms(v_acc - v_true[SETTLE:])
    d_acc = np.sum(v_acc[1:]) * p.dt
    acc_d = 100 * (d_acc - (d_true[-1] - d_true[SETTLE])) / (d_true[-1] - d_true[SETTLE])
    print(f"\nboat over {span:.0f} m: velocity RMS error fused {fused_v:.4f} m/s (RTS-smoothed {smooth_v:.4f}), "
          f"impeller only {imp_v:.4f}, accelerometer only {acc_v:.4f}; ratios {imp_v / fused_v:.1f}x, "
          f"{acc_v / fused_v:.1f}x")
    print(f"distance error fused {fused_d:+.3f} %, impeller only {imp_d:+.3f} %, accelerometer only {acc_d:+.3f} %")
    print(f"filter flags: {({k: n for k, n in proc.counts.items() if n})}")
    assert span > 1990.0
    # The bounds. Measured on this seed: ~0.02 m/s and ~0.1 %; the impeller's missed pulses
    # (1 %, a random walk of ±0.11 m steps) and the accelerometer's slow error (≈0.002 m/s^2 left
    # after the rest calibration) limit it; see src/orac/gateway/fusion.py.
    assert fused_v <= 0.03
    assert abs(fused_d) <= 0.5
    assert fused_v < imp_v and fused_v < acc_v
    assert smooth_v < fused_v  # the forward-backward pass removes the filter's lag


def test_distance_is_eq_5_33(course: h.Prepared) -> None:
    """The node's distance is c x pulses (eq. 5.33) with the measured-course c."""
    p = course
    pulses = np.asarray(p.session.stimulus["stimulus/boat-1.csv"][1]["impeller_pulses"][0])
    assert np.allclose(p.boat.distance_m, (pulses - pulses[0]) * p.impeller_m_per_pulse)
