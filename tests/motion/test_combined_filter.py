"""The combined seat + boat filter the thesis names as future work (6.5).

With an accelerometer on the seat (simulated here: the seat's true absolute
acceleration plus a 0.1 m/s^2 bias and 0.03 m/s^2 noise) and its encoder in the
same state vector, the seat accelerometer becomes a second reading of the
boat's acceleration; the boat's speed error falls against the boat-only filter.
"""

from __future__ import annotations

from gateway import fusion
from tests.motion import harness as h

SETTLE = 500


def test_combined_filter_improves_on_the_boat_filter() -> None:
    p = h.prepare(seconds=60.0, seed=6, seat_accelerometer=True)
    v_true = p.truth["boat_velocity_m_s"]
    errors = {}
    for combined in (False, True):
        proc = fusion.processor_for(h.config({"seat_accelerometer": combined}), record_history=True)
        assert proc is not None and proc.filter.with_seat == combined
        out = fusion.replay(p.records, proc)
        idx, v = h.stream(out, "velocity", proc.lag_samples)
        ok = idx >= SETTLE
        errors[combined] = h.rms(v[ok] - v_true[idx[ok]])
        if combined:
            smoothed = fusion.smooth(proc)
            bias = smoothed[-1, fusion.BS]
    print(f"\nboat velocity RMS error: boat filter {errors[False]:.4f} m/s, combined seat + boat filter "
          f"{errors[True]:.4f} m/s (x{errors[False] / errors[True]:.2f}); seat accelerometer bias found "
          f"{bias:.3f} m/s^2 (truth 0.1)")
    assert errors[True] < errors[False]
    assert abs(bias - 0.1) < 0.02
