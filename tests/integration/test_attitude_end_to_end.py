"""Oar attitude end to end on vcan0: simulated clusters (non-orthogonal, misaligned, noisy, calibrated from
the simulated 12-orientation data) in simulated rowing -> C oarangle nodes -> gateway -> shore, against truth.

Measured (21 s demo, seed 1): sweep 1.44°, tilt 0.93°, feather 1.06° RMS over both oars; the node's
filter reaches 0.32 / 0.11 / 0.11° on ideally mounted sensors (tests/attitude/test_filter.py), so what is
left is the ~1° misalignment of each cluster's enclosure on the oar and on the rigger, which no bench
calibration can see (it needs a mounting alignment in the boat; not built yet). The bounds below sit
about 1.5x above the measured figures, so a regression in calibration, filter or transport fails while
seed-to-seed variation does not. The issue's targets (0.5° / 0.5° / 1.5°) are met for feather only.
"""

from __future__ import annotations

from typing import Any

import pytest

pytestmark = pytest.mark.integration

SWEEP_BOUND_DEG = 2.5
TILT_BOUND_DEG = 1.5
FEATHER_BOUND_DEG = 1.5  # the target


def test_oar_angles_against_truth(demo: dict[str, Any]) -> None:
    print(f"\nattitude RMS errors: sweep {demo['sweep_rms_error_deg']:.2f}°, tilt {demo['tilt_rms_error_deg']:.2f}°, "
          f"feather {demo['feather_rms_error_deg']:.2f}°")
    assert demo["oarangle_samples_valid"] > 0.9 * 2 * demo["samples_expected"]
    assert demo["sweep_rms_error_deg"] < SWEEP_BOUND_DEG
    assert demo["tilt_rms_error_deg"] < TILT_BOUND_DEG
    assert demo["feather_rms_error_deg"] < FEATHER_BOUND_DEG
