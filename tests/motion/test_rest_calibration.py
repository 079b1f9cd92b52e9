"""`orac calibrate boat --rest`: the boat accelerometer's rest calibration with its residual and what a rest
cannot observe, from the rest the simulator records in the typical field (the boat trimmed 0.2 deg x N(0,1)
differently from rowing)."""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from orac.instruments.boat import calibrate as cal
from orac.sim import field as fx
from orac.sim import scenario

ORAC = str(Path(__file__).resolve().parents[2] / ".venv" / "bin" / "orac")


@pytest.fixture(scope="module")
def rest(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("rest")
    scenario.write_session(out, scenario.simulate("steady", "1x", 1.0, 30.0, 100.0, 7,
                                                  field=fx.Field.build("typical", [])))  # fmt: skip
    return out / "calibration" / "boat-1-rest.csv"


def _codes(path: Path) -> np.ndarray:
    from orac.instruments.records import read_columns

    r = read_columns(path, ("acc_x", "acc_y", "acc_z"))
    return np.column_stack([r[f"acc_{a}"] for a in "xyz"])


def test_rest_report_against_its_numpy_reference(rest: Path) -> None:
    codes = _codes(rest)
    rep = cal.rest_report(codes)
    f = codes * cal.ACC_LSB
    # reference: the mean specific force's direction in the x-z plane, and the mean's standard error
    assert rep["mounting_tilt"] == pytest.approx(math.atan2(f[:, 0].mean(), f[:, 2].mean()), abs=1e-12)
    se = f[:, 0].std() / math.sqrt(len(f)) / np.linalg.norm(f.mean(axis=0))
    assert rep["tilt_standard_error_deg"] == pytest.approx(math.degrees(se), rel=1e-9)
    # 0.02 m/s^2 noise over 1000 samples: 0.0006 m/s^2, 0.004 deg; bound 2x
    assert float(rep["surge_bias_standard_error_m_s2"]) < 2 * 0.02 / math.sqrt(len(f))
    assert "trim" in str(rep["not_observable"])


def test_cli_prints_the_residual_and_what_it_cannot_see(rest: Path, tmp_path: Path) -> None:
    r = subprocess.run([ORAC, "calibrate", "boat", "--rest", str(rest)], capture_output=True, text=True,
                       cwd=tmp_path, timeout=60)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "residual (standard error)" in r.stdout
    assert "not observable: the difference between the boat's trim" in r.stdout
    assert "mounting_tilt = " in r.stdout
