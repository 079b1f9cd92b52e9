"""orac calibrate oarangle: recovers the simulator's sensor axes; refuses bad records with a clear error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from orac.instruments.oarangle import calibrate as cal
from orac.sim import scenario
from orac.sim.output import read_manifest


@pytest.fixture(scope="module")
def sim_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sim")
    scenario.generate(out, seconds=2.0, rate_spm=30.0, seed=4)
    return out


def _record(sim_dir: Path) -> dict[str, np.ndarray]:
    return cal.read_record(sim_dir / "calibration" / "oarangle-1-12orient.csv")


def test_calibration_recovers_axes_gains_offsets(sim_dir: Path) -> None:
    params, report = cal.calibrate(_record(sim_dir))
    inst = read_manifest(sim_dir).parameters["instances"]["oarangle-1"]
    for prefix, (key, kind) in cal.TRIADS.items():
        m = np.array([[params[f"{key}_m{i}{j}"] for j in (1, 2, 3)] for i in (1, 2, 3)])
        true = np.array(inst[prefix]["axes_in_enclosure"]) * np.array(inst[prefix]["gains"])[:, None]
        p = m @ true  # identity if the calibration undoes the axes and gains (up to scale for the mag)
        scale = np.cbrt(np.linalg.det(p))
        # each pose is misplaced by ~0.2 deg (sim placement_error_deg): the fitted axes can be off by
        # about that much, 0.35 deg = 6e-3 allows for the worst of 9 elements.
        assert np.max(np.abs(p / scale - np.eye(3))) < 6e-3
        if kind == "acc":
            assert abs(scale - 1) < 2e-3  # gravity's magnitude is known
        offsets = np.array([params[f"{key}_offset_{a}"] for a in "xyz"])
        noise = inst[prefix]["noise"]
        # offsets: mean of 600 samples in 12 poses, plus the misplacement's leak: a few noise sigmas
        assert np.max(np.abs(offsets - np.array(inst[prefix]["offsets"]))) < 1.5 * noise
        assert report[prefix]["worst_pose_deg"] < 1.0
    assert 50 < float(params["earth_field"]) < 64


def test_missing_pose_is_a_clear_error(sim_dir: Path) -> None:
    rec = _record(sim_dir)
    keep = ~((rec["placement"] == 1) & (rec["turn"] == 2))
    with pytest.raises(cal.CalibrationError, match=r"pose 7 of 12 \(placement 1, turn 2\) is missing"):
        cal.calibrate({k: v[keep] for k, v in rec.items()})


def test_wrong_pose_is_a_clear_error(sim_dir: Path) -> None:
    rec = _record(sim_dir)
    # the person turned about X_F when the guide asked for Z_F: label turn 1 data as turn 2 and back
    t = rec["turn"].copy()
    sel = rec["placement"] == 0
    t[sel & (rec["turn"] == 1)] = 2
    t[sel & (rec["turn"] == 2)] = 1
    with pytest.raises(cal.CalibrationError, match="not the expected one"):
        cal.calibrate({**rec, "turn": t})


def test_moving_enclosure_is_a_clear_error(sim_dir: Path) -> None:
    rec = {k: v.copy() for k, v in _record(sim_dir).items()}
    sel = (rec["placement"] == 2) & (rec["turn"] == 0)
    rec["oar_acc_x"][sel] += (np.arange(sel.sum()) % 2 * 400).astype(rec["oar_acc_x"].dtype)
    with pytest.raises(cal.CalibrationError, match="not still in pose 9"):
        cal.calibrate(rec)


def test_saturated_axis_is_a_clear_error(sim_dir: Path) -> None:
    rec = {k: v.copy() for k, v in _record(sim_dir).items()}
    rec["rig_mag_z"][:10] = 32767
    with pytest.raises(cal.CalibrationError, match="full scale"):
        cal.calibrate(rec)


def test_cli_reports_and_writes_parameters(sim_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.json"
    rc = cal.main([str(sim_dir / "calibration" / "oarangle-2-12orient.csv"), "--out", str(out)])
    assert rc == 0 and out.exists()
    text = capsys.readouterr().out
    assert "12 of 12 poses" in text and "non-orthogonality" in text
    assert cal.main([str(tmp_path / "missing.csv")]) == 1
