"""Force nodes end to end on vcan0: simulator -> C oarlock and stretcher nodes (calibrated from the
simulated rigs, as `orac calibrate` does it) -> gateway -> Zenoh -> shore, judged against truth.

Budgets (issue 5): pin force 1 % of full scale (2500 N, the bridge ADC's range) rms; stretcher centre of
force 5 mm rms while |F| > 100 N and normal force 1 % of full scale (2000 N). Offline, the same C chains
reach ~3 N (0.13 %), ~6 N (0.3 %) and ~0.3 mm (tests/forces), so a failure here means the bus, the
configuration over SDO or the decoding lost something, not the estimators.

The assertions sit at ~2x what this session (seed 2027, 34 spm, ideal field, 21 s: deterministic) measured,
so a regression shows long before the issue's budget is reached (issue 13, item 8): pin force 0.159 % FS,
centre of force 0.36 mm, normal force 0.365 % FS (the anti-alias filter's group delay on the foot force's
slope), work per stroke worst -0.84 %, catch factor 6.8 ms, peak foot force 0.05 %.
"""

from __future__ import annotations

from typing import Any

import pytest

pytestmark = pytest.mark.integration


def test_demo_reports_force_errors_within_budget(demo: dict[str, Any]) -> None:
    summary = demo
    print({k: v for k, v in summary.items() if "force" in k or "cof" in k})
    assert summary["pin_force_rms_error_pct_fs"] < 0.32  # budget 1 %
    assert summary["stretcher_cof_rms_error_mm"] < 0.72  # budget 5 mm
    assert summary["stretcher_force_rms_error_pct_fs"] < 0.73  # budget 1 %


def test_work_per_stroke_against_truth(demo: dict[str, Any]) -> None:
    """DESIGN §10: power within ±2 % of simulated truth (commercial systems: -8 % to -48 %, Holt 2021).
    Shore's work per stroke (moment arm x pin force over the oar angle, both from the nodes) against the
    simulator's handle power over the drive. Measured (21 s demo): mean -0.35 %, worst -0.84 %, 20 strokes."""
    print(f"\nwork per stroke: mean {demo['stroke_work_error_pct_mean']:+.2f} %, worst "
          f"{demo['stroke_work_error_pct_worst']:+.2f} % over {demo['stroke_work_strokes_judged']} strokes")
    assert demo["stroke_work_strokes_judged"] >= 16  # ~9.5 strokes per oar after the 2 s start
    assert abs(demo["stroke_work_error_pct_worst"]) < 1.7  # DESIGN: 2 %
    # catch factor: the seat node's velocity against the oar attitude node's catch, vs the same from truth;
    # measured 6.8 ms RMS (the seat filter's ~10 ms lag and the catch's sample); peak foot force 0.05 %
    assert demo["catch_factor_error_ms_rms"] < 13.5
    assert abs(demo["peak_foot_force_error_pct_worst"]) < 0.11
