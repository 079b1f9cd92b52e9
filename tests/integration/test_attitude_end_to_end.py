"""Oar attitude end to end on vcan0: simulated clusters (non-orthogonal, misaligned, noisy, calibrated from
the simulated 12-orientation data and aligned on the oar and rigger from the simulated in-boat mounting poses)
in simulated rowing -> C oarangle nodes -> gateway -> shore, against truth.

Measured (21 s demo, seed 1): sweep 0.62°, tilt 0.19°, feather 0.21° RMS over both oars (oar 1
0.53 / 0.17 / 0.17°, oar 2 0.71 / 0.20 / 0.23°). Before the mounting alignment (bench calibration only) it
was 1.44 / 0.93 / 1.06°: the ~1° misalignment of each cluster's enclosure on the oar and on the rigger,
which no bench calibration can see; the alignment (orac calibrate oarangle --mount, four poses held still
with the boat at rest) recovers each mount to ~0.1-0.25° (tests/attitude/test_mount_alignment.py). The
node's filter reaches 0.32 / 0.11 / 0.11° on ideally mounted sensors (tests/attitude/test_filter.py). The
bounds below sit about 1.5x above the measured figures, so a regression in calibration, alignment, filter
or transport fails while seed-to-seed variation does not. The issue's targets (0.5° / 0.5° / 1.5°) are met
for tilt and feather; sweep is not yet.
"""

from __future__ import annotations

from typing import Any

import pytest

from orac.instruments import oarangle

pytestmark = pytest.mark.integration

SWEEP_BOUND_DEG = 0.95
TILT_BOUND_DEG = 0.3
FEATHER_BOUND_DEG = 0.32


def test_oar_angles_against_truth(demo: dict[str, Any]) -> None:
    print(f"\nattitude RMS errors: sweep {demo['sweep_rms_error_deg']:.2f}°, tilt {demo['tilt_rms_error_deg']:.2f}°, "
          f"feather {demo['feather_rms_error_deg']:.2f}°")
    judged = demo["samples_expected"] - round(oarangle.SETTLE_S * 100)  # after the filter's start transient
    assert demo["oarangle_samples_valid"] > 0.95 * 2 * judged
    assert demo["sweep_rms_error_deg"] < SWEEP_BOUND_DEG
    assert demo["tilt_rms_error_deg"] < TILT_BOUND_DEG
    assert demo["feather_rms_error_deg"] < FEATHER_BOUND_DEG
