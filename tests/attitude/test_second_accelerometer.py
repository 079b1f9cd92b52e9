"""The optional second loom accelerometer (thesis eq. 4.86-4.87): simulated between the pin and the cluster,
calibrated on the bench like the others (0x2106), and cancelled against the first on the node.

Measured (21 s demo, seed 1, both oars, `orac demo --second-accelerometer`: the C node, equal to the numpy
reference run offline to 0.1 mdeg): with the cancellation sweep/tilt/feather are 0.93-1.25 / 0.34-0.44 /
0.23 deg (0.86-0.92 / 0.29-0.33 / 0.18-0.21 deg in this test's 12 s), against 0.23 / 0.06 / 0.15 deg for the
single accelerometer with the filter's predicted rotational term; even with exact calibration the
cancellation gives 0.53-0.55 deg of sweep (against 0.15-0.31). The difference 2 acc2 - acc1 doubles both
accelerometers' noise and, worse, their relative misalignment: 0.1 deg of bench placement error between
the two is 0.035 m/s^2 of false horizontal acceleration, which the field's 21.5 deg from the vertical turns
into ~0.5 deg of sweep. So the option is there for a cluster that has the accelerometer, and the filter
stays the default; the bounds below are ~1.5x the measured figures so a regression shows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from orac.instruments import oarangle as inst
from orac.instruments.oarangle import calibrate as cal
from orac.sim import scenario
from orac.sim.output import read_manifest, read_setup, read_stimulus, read_truth

SECOND_M = (0.0, 0.125, 0.015)  # half way from the pin to the loom cluster (0, 0.25, 0.03), in line


@pytest.fixture(scope="module")
def sim_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sim")
    scenario.generate(out, seconds=12.0, seed=1, second_accelerometer_m=SECOND_M)
    return out


def test_the_cancellation_removes_the_rotational_term_exactly(sim_dir: Path) -> None:
    truth, _u, _ = read_truth(sim_dir / "truth.parquet")
    side = -1 if inst._side(read_setup(sim_dir), 1) == "starboard" else 1
    rot = scenario.oar_rotation(side, truth["oar1_sweep_rad"], truth["oar1_tilt_rad"], truth["oar1_feather_rad"])
    om = np.column_stack([truth[f"oar1_omega_{a}_rad_s"] for a in "xyz"])
    od = np.column_stack([truth[f"oar1_omega_dot_{a}_rad_s2"] for a in "xyz"])
    f1 = np.column_stack([truth[f"oar1_loom_specific_force_{a}_m_s2"] for a in "xyz"])

    def term(x: np.ndarray) -> np.ndarray:  # eq. 4.67-4.68, rigger frame
        out: np.ndarray = np.cross(od, x) + np.cross(om, np.cross(om, x))
        return out

    def at(r: np.ndarray) -> np.ndarray:  # the specific force at r on the oar, oar frame, from f1 and truth rates
        rr, r1 = np.einsum("nij,j->ni", rot, r), np.einsum("nij,j->ni", rot, np.array([0.0, 0.25, 0.03]))
        out: np.ndarray = f1 + np.einsum("nji,nj->ni", rot, term(rr) - term(r1))
        return out

    f2, pin = at(np.array(SECOND_M)), at(np.zeros(3))
    ratio = inst.node_parameters(sim_dir, read_setup(sim_dir), 1)["second_accelerometer_lever_ratio"]
    assert ratio == pytest.approx(2.0)
    from orac.instruments.oarangle import reference as ref

    np.testing.assert_allclose(ref.two_accelerometer(f1, f2, float(ratio)), pin, atol=1e-9)  # eq. 4.87 exact
    assert np.abs(f1 - pin).max() > 5.0  # while the loom cluster alone reads metres per second squared more


def test_second_accelerometer_is_recorded_and_calibrated(sim_dir: Path) -> None:
    stim = read_stimulus(sim_dir / "stimulus" / "oarangle-1.csv")
    assert all(f"oar_acc2_{a}" in stim for a in "xyz")
    params, report = cal.calibrate(cal.read_record(sim_dir / "calibration" / "oarangle-1-12orient.csv"))
    assert "oar_acc2" in report and report["oar_acc2"]["worst_pose_deg"] < 1.0
    m = np.array([[params[f"loom_second_accelerometer_m{i}{j}"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    assert np.abs(m - np.eye(3)).max() < 0.1  # near identity: gains ~2 %, axes ~1 deg off
    aligned = inst.node_parameters(sim_dir, read_setup(sim_dir), 1)
    assert aligned["loom_second_accelerometer_m11"] != params["loom_second_accelerometer_m11"]  # mount folded in


def test_cancellation_end_to_end_offline_against_the_filter(sim_dir: Path) -> None:
    manifest = read_manifest(sim_dir)
    two = [inst.offline_errors(sim_dir, manifest, o) for o in (1, 2)]
    print(f"\ntwo accelerometers (eq. 4.87): {two}")
    for e in two:
        assert e["sweep_rms_error_deg"] < 1.9 and e["tilt_rms_error_deg"] < 0.7 and e["feather_rms_error_deg"] < 0.4


def test_a_second_accelerometer_beyond_the_cluster_is_refused(tmp_path: Path) -> None:
    scenario.generate(tmp_path, seconds=1.0, seed=2, second_accelerometer_m=(0.0, 0.5, 0.06))
    with pytest.raises(ValueError, match="between the pin and the loom cluster"):
        inst.node_parameters(tmp_path, read_setup(tmp_path), 1)
