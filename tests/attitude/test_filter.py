"""The recursive attitude filter (att_filter_update): C against its numpy reference, and against simulated rowing.

The loom cluster sits 0.25 m from the pin; in a racing stroke its accelerometer reads up to ~20 m/s^2 of
rotational term (eq. 4.67-4.68), which turns the per-sample estimator's sweep into tens of degrees. The
filter predicts that term from its own angular rate and acceleration and the lever arm. Here the sensors are
ideal apart from white noise (the simulator's truth field and specific force in each cluster frame, noise as
the data sheet: 0.05 uT, 0.02 m/s^2 per axis): what remains is the estimator's own error, not mounting or
calibration (those are in the end-to-end test).
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from orac.bench import attitude as bench
from orac.instruments import oarangle as inst
from orac.instruments.oarangle import reference as ref
from orac.sim import scenario
from orac.sim.output import read_setup, read_truth

pytestmark = pytest.mark.skipif(not bench.TOOL.exists(), reason="build/host not built (cmake --build build/host)")

SETTINGS = (inst.FILTER_JERK_DENSITY, inst.FILTER_MAG_NOISE_UT, inst.FILTER_ACC_NOISE_M_S2)
LEVER = np.array([0.0, 0.25, 0.03])  # orac.sim.sensors.SensorSuite.loom_cluster_m


# A loom cluster 6 mm off the nominal position across the shaft and 6 mm nearer it (a tape's +-5 mm is one sd)
LEVER_OFFSET = np.array([0.006, 0.0, -0.006])
LEVER_SIGMA = (0.005, 0.0, 0.005)  # as node_parameters: the tape's tolerance on x and z, y held


def _session(out: object, lever_true: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    """(observations (n, 12), true angles (n, 3) deg, starboard) of oar 1 of the session in ``out``, the loom
    accelerometer at ``lever_true`` from the pin (the simulator's own cluster sits at LEVER)."""
    from pathlib import Path

    out = Path(str(out))
    truth, _u, _ = read_truth(out / "truth.parquet")
    side = -1 if inst._side(read_setup(out), 1) == "starboard" else 1
    rot = scenario.oar_rotation(side, truth["oar1_sweep_rad"], truth["oar1_tilt_rad"], truth["oar1_feather_rad"])
    f_oar = np.column_stack([truth[f"oar1_loom_specific_force_{a}_m_s2"] for a in "xyz"])
    b_oar = np.column_stack([truth[f"oar1_loom_field_{a}_ut"] for a in "xyz"])
    om = np.column_stack([truth[f"oar1_omega_{a}_rad_s"] for a in "xyz"])
    od = np.column_stack([truth[f"oar1_omega_dot_{a}_rad_s2"] for a in "xyz"])

    def term(lever: np.ndarray) -> np.ndarray:
        rr = np.einsum("nij,j->ni", rot, lever)
        out: np.ndarray = np.cross(od, rr) + np.cross(om, np.cross(om, rr))
        return out

    f_rig = np.einsum("nij,nj->ni", rot, f_oar) - term(LEVER)
    if np.any(lever_true != LEVER):  # the specific force where the cluster really is
        f_oar = np.einsum("nji,nj->ni", rot, f_rig + term(lever_true))
    b_rig = np.einsum("nij,nj->ni", rot, b_oar)
    rng = np.random.default_rng(3)
    obs = np.hstack([b_oar + rng.normal(0, 0.05, b_oar.shape), f_oar + rng.normal(0, 0.02, f_oar.shape),
                     b_rig + rng.normal(0, 0.05, b_rig.shape), f_rig + rng.normal(0, 0.02, f_rig.shape)])  # fmt: skip
    angles = np.column_stack([truth[f"oar1_{a}_deg"] for a in ("sweep", "tilt", "feather")])
    return obs, angles, side < 0


@pytest.fixture(scope="module")
def session_dir(tmp_path_factory: pytest.TempPathFactory) -> object:
    out = tmp_path_factory.mktemp("sim")
    scenario.generate(out, seconds=8.0, rate_spm=34.0, seed=11, calibration=False)
    return out


@pytest.fixture(scope="module")
def rowing(session_dir: object) -> tuple[np.ndarray, np.ndarray, bool]:
    """(observations (n, 12), true angles (n, 3) deg, starboard) of oar 1 over 8 s of 34 spm rowing."""
    return _session(session_dir, LEVER)


@pytest.fixture(scope="module")
def offset_rowing(session_dir: object) -> tuple[np.ndarray, np.ndarray, bool]:
    """The same, with the loom cluster at LEVER + LEVER_OFFSET while the filter is told LEVER."""
    return _session(session_dir, LEVER + LEVER_OFFSET)


def _c_filter(obs: np.ndarray, starboard: bool, sigma: tuple[float, float, float] | None = None) -> np.ndarray:
    """The C filter's rows; with ``sigma`` it estimates the lever arm and each row carries it (columns 15-17)."""
    extra = () if sigma is None else sigma
    spec = ",".join(str(x) for x in (*inst.FILTER_JERK_DENSITY, *SETTINGS[1:], *LEVER, 0.01, *extra))
    text = "\n".join(" ".join(f"{x:.9g}" for x in row) for row in obs) + "\n"
    args = [str(bench.TOOL), "--base-weight", str(inst.BASE_WEIGHT), "--constant", "20", "--filter", spec]
    args += [] if sigma is None else ["--print-lever"]
    out = subprocess.run(args + (["--starboard"] if starboard else []), input=text, capture_output=True, text=True,
                         check=True)  # fmt: skip
    rows: np.ndarray = np.loadtxt(out.stdout.splitlines(), ndmin=2)
    assert np.all(rows[:, -1] == 0), "the filter refused a sample"
    return rows


def _rms_errors(est_deg: np.ndarray, truth_deg: np.ndarray, skip: int = round(inst.SETTLE_S * 100)) -> np.ndarray:
    e = est_deg - truth_deg
    e[:, 2] = (e[:, 2] + 180.0) % 360.0 - 180.0
    out: np.ndarray = np.sqrt(np.mean(e[skip:] ** 2, axis=0))
    return out


def test_c_filter_matches_numpy_reference(rowing: tuple[np.ndarray, np.ndarray, bool]) -> None:
    obs, _truth, starboard = rowing
    n = 300  # 3 s: through a whole stroke (catch, drive, feathering, recovery)
    rows = _c_filter(obs[:n], starboard)
    f = ref.Filter(*SETTINGS, LEVER, 0.01, inst.BASE_WEIGHT, 20.0)
    a_ref = np.array([f.update(o)[0] for o in obs[:n]])
    # float (C) against float64: the estimate is re-linearised every sample, so rounding does not accumulate;
    # 2e-4 (0.01 deg) is ~20x the per-sample float error seen, 30x below the filter's own error.
    assert np.abs(rows[:, :9].reshape(-1, 3, 3) - a_ref).max() < 2e-4
    assert rows[0, 11] == 1 and not rows[1:, 11].any()  # started once, never reset


def test_filter_removes_the_rotational_term(rowing: tuple[np.ndarray, np.ndarray, bool]) -> None:
    obs, truth, starboard = rowing
    filtered = _rms_errors(_c_filter(obs, starboard)[:, 12:15] * 180 / np.pi, truth)
    per_sample = np.array([np.degrees(ref.angles(ref.estimate(o, None, inst.BASE_WEIGHT, 20.0)[0], starboard))
                           for o in obs])  # fmt: skip
    static = _rms_errors(per_sample, truth)
    print(f"\nper-sample estimator RMS sweep/tilt/feather {static.round(3)} deg; filter {filtered.round(3)} deg")
    assert static[0] > 10.0  # the rotational term ruins the per-sample estimate (47 deg in 30 s of 34 spm)
    # measured 0.13-0.24 / 0.05-0.08 / 0.10-0.12 deg over seeds 11-14 at 24-38 spm (with one jerk density for
    # all axes it was 0.36-0.45 / 0.12-0.16 / 0.12-0.14): bounds at ~1.5x the worst, well inside the targets
    # 0.5/0.5/1.5 deg; the per-sample noise floor alone is 0.53 deg of sweep (the filter averages below it)
    assert filtered[0] < 0.35 and filtered[1] < 0.15 and filtered[2] < 0.2


def test_a_filter_locked_where_no_oar_can_be_starts_again(rowing: tuple[np.ndarray, np.ndarray, bool]) -> None:
    """attitude.h ATT_FILTER_OUTBOARD_MIN/_TILT_MAX: the first 30 samples show the loom cluster turned 150 deg
    about the pin (pointing inboard: no oar in a gate can); the filter starts there, and after 10 implausible
    samples starts again from the static estimate, until the observations are an oar's again. C and numpy
    reset on the same samples and agree; the filter then converges as from a good start."""
    obs, truth, starboard = rowing
    n, bad = 400, 30
    turned = obs[:n].copy()
    c, s = np.cos(np.radians(150.0)), np.sin(np.radians(150.0))
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    for k in range(bad):  # the loom's vectors as if the loom were turned by rz in the rigger frame
        turned[k, 0:3] = rz.T @ turned[k, 0:3]
        turned[k, 3:6] = rz.T @ turned[k, 3:6]
    rows = _c_filter(turned, starboard)
    f = ref.Filter(*SETTINGS, LEVER, 0.01, inst.BASE_WEIGHT, 20.0)
    out = [f.update(o) for o in turned]
    resets_ref = [k for k, (_a, r) in enumerate(out) if r]
    resets_c = [k for k in range(n) if rows[k, 11] == 1]
    print(f"\nresets: C {resets_c}, numpy {resets_ref}")
    assert resets_c == resets_ref and len(resets_c) >= 2 and resets_c[0] == 0
    assert np.abs(rows[:, :9].reshape(-1, 3, 3) - np.array([a for a, _r in out])).max() < 2e-4
    late = _rms_errors(rows[:, 12:15] * 180 / np.pi, truth[:n], skip=resets_c[-1] + 200)
    assert late[0] < 0.5, late


def test_c_filter_estimating_the_lever_arm_matches_numpy(offset_rowing: tuple[np.ndarray, np.ndarray, bool]) -> None:
    obs, _truth, starboard = offset_rowing
    n = 300
    rows = _c_filter(obs[:n], starboard, LEVER_SIGMA)
    f = ref.Filter(*SETTINGS, LEVER, 0.01, inst.BASE_WEIGHT, 20.0, LEVER_SIGMA)
    out = [(f.update(o)[0], f.lever_arm) for o in obs[:n]]
    # measured 8e-7 (rotation) and 2e-9 m (lever arm) over 8 s: the bounds as the 9-state filter's
    assert np.abs(rows[:, :9].reshape(-1, 3, 3) - np.array([a for a, _r in out])).max() < 2e-4
    assert np.abs(rows[:, 15:18] - np.array([r for _a, r in out])).max() < 1e-5
    assert rows[0, 11] == 1 and not rows[1:, 11].any()
    # held through the start transient (ATT_FILTER_LEVER_HOLD_S, 200 samples at 100 Hz), estimated after it
    hold = round(ref.LEVER_HOLD_S / 0.01)
    assert np.all(rows[:hold, 15:18].astype(np.float32) == np.float32(LEVER))
    assert np.abs(rows[-1, 15:18] - LEVER).max() > 1e-3


def test_filter_recovers_a_lever_arm_offset(offset_rowing: tuple[np.ndarray, np.ndarray, bool]) -> None:
    """The loom cluster sits 6 mm off where the user measured it (x, z): with the arm held, the rotational term's
    error reads as sweep (1.44 deg RMS measured); with x and z estimated from the tape's 5 mm the filter finds the
    offset within a stroke or two and the sweep error is the exact arm's again."""
    obs, truth, starboard = offset_rowing
    held = _rms_errors(_c_filter(obs, starboard)[:, 12:15] * 180 / np.pi, truth)
    rows = _c_filter(obs, starboard, LEVER_SIGMA)
    estimated = _rms_errors(rows[:, 12:15] * 180 / np.pi, truth)
    found = rows[-1, 15:18] - LEVER
    print(f"\nheld arm: RMS sweep/tilt/feather {held.round(3)} deg; estimated: {estimated.round(3)} deg, "
          f"offset found {np.round(found * 1e3, 2)} mm of {LEVER_OFFSET * 1e3} mm")
    assert held[0] > 1.0  # measured 1.44 deg: the offset matters
    # measured 0.16 / 0.064 / 0.095 deg (the exact arm: 0.13-0.24 / 0.05-0.08 / 0.10-0.12, see above)
    assert estimated[0] < 0.3 and estimated[1] < 0.15 and estimated[2] < 0.2
    # measured 5.49 and -5.58 mm after 8 s (the filter's own sigma then 1.1 and 0.9 mm): within 1 mm of the
    # offset, twice the error seen; the along-shaft component is held exactly
    assert np.abs(found - LEVER_OFFSET).max() < 1e-3 and found[1] == 0.0
