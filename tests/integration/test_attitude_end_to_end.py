"""Oar attitude end to end on vcan0: simulated clusters (non-orthogonal, misaligned, noisy, calibrated from
the simulated 12-orientation data and aligned on the oar and rigger from the simulated in-boat mounting poses)
in simulated rowing -> C oarangle nodes -> gateway -> shore, against truth.

Measured (21 s demo, seed 1, judged after the filter's 2 s start transient): sweep 0.23°, tilt 0.06°,
feather 0.15° RMS over both oars (oar 1 0.229 / 0.065 / 0.151°, oar 2 0.235 / 0.056 / 0.152°), the same to
0.1 mdeg as the numpy reference of the filter run offline on the same stimulus. The same filter with the
bench calibration but no mounting alignment gives 1.41 / 1.02 / 1.08° (the ~1° misalignment of each
cluster's enclosure on the oar and on the rigger, which no bench calibration can see), and with no
calibration at all 6.5 / 2.4 / 2.9°: the demo prints all three. History: 0.62 / 0.19 / 0.21° with one
jerk density for all axes (the sweep acceleration then soaked up accelerometer innovations); 47 / 9 / 12°
without the filter. The bounds sit ~1.5x above the measured figures and below the issue's targets
(0.5° / 0.5° / 1.5°), so a regression in calibration, alignment, filter or transport fails.
"""

from __future__ import annotations

from typing import Any

import pytest

from orac.instruments import oarangle

pytestmark = pytest.mark.integration

SWEEP_BOUND_DEG = 0.35
TILT_BOUND_DEG = 0.1
FEATHER_BOUND_DEG = 0.23


def test_oar_angles_against_truth(demo: dict[str, Any]) -> None:
    print(f"\nattitude RMS errors: sweep {demo['sweep_rms_error_deg']:.2f}°, tilt {demo['tilt_rms_error_deg']:.2f}°, "
          f"feather {demo['feather_rms_error_deg']:.2f}°")
    judged = demo["samples_expected"] - round(oarangle.SETTLE_S * 100)  # after the filter's start transient
    assert demo["oarangle_samples_valid"] > 0.95 * 2 * judged
    assert demo["sweep_rms_error_deg"] < SWEEP_BOUND_DEG
    assert demo["tilt_rms_error_deg"] < TILT_BOUND_DEG
    assert demo["feather_rms_error_deg"] < FEATHER_BOUND_DEG
    # what calibration buys, printed by the demo: each stage must matter
    for a in ("sweep", "tilt", "feather"):
        assert demo[f"bench_only_{a}_rms_error_deg"] > 3 * demo[f"{a}_rms_error_deg"]
        assert demo[f"uncalibrated_{a}_rms_error_deg"] > demo[f"bench_only_{a}_rms_error_deg"]
