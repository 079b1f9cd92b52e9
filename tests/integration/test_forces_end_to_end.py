"""Force nodes end to end on vcan0: simulator -> C oarlock and stretcher nodes (calibrated from the
simulated rigs, as `orac calibrate` does it) -> gateway -> Zenoh -> shore, judged against truth.

Budgets (issue 5): pin force 1 % of full scale (2500 N, the bridge ADC's range) rms; stretcher centre of
force 5 mm rms while |F| > 100 N and normal force 1 % of full scale (2000 N). Offline, the same C chains
reach ~3 N (0.13 %), ~6 N (0.3 %) and ~0.3 mm (tests/forces), so a failure here means the bus, the
configuration over SDO or the decoding lost something, not the estimators.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ORAC = str(ROOT / ".venv" / "bin" / "orac")
pytestmark = pytest.mark.integration


def test_demo_reports_force_errors_within_budget(tmp_path: Path) -> None:
    res = subprocess.run([ORAC, "demo", "--seconds", "20", "--json", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    summary = json.loads(res.stdout.strip().splitlines()[-1])
    print({k: v for k, v in summary.items() if "force" in k or "cof" in k})
    assert summary["pin_force_rms_error_pct_fs"] < 1.0
    assert summary["stretcher_cof_rms_error_mm"] < 5.0
    assert summary["stretcher_force_rms_error_pct_fs"] < 1.0
