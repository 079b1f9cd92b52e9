"""The stretcher node's estimate (C, through ``orac-stretcher-process``) against numpy, the thesis's own
coefficient tables and simulated truth, and ``orac calibrate stretcher`` on good and bad records."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from orac.instruments import stretcher as instrument
from orac.instruments.stretcher import calibrate as cal_tool
from orac.instruments.stretcher import reference as ref
from orac.sim import sensors as sn
from orac.sim.output import Manifest, read_setup, read_stimulus, read_truth

TOOL = Path(__file__).resolve().parents[2] / "build" / "host" / "bin" / "orac-stretcher-process"
SATURATED, COF_UNDEFINED, PULL, NOT_CALIBRATED = 2, 4, 8, 32


def run_tool(codes: np.ndarray | list[str], push: np.ndarray, pull: np.ndarray | None = None,
             **options: float) -> tuple[np.ndarray, str]:
    """Columns: normal, shear, x, y, residual, status; and stderr (the sets' condition)."""
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    argv = [str(TOOL), "--push", ",".join(repr(float(c)) for c in np.ravel(push))]
    if pull is not None:
        argv += ["--pull", ",".join(repr(float(c)) for c in np.ravel(pull))]
    for key, value in options.items():
        argv += ["--" + key.replace("_", "-"), repr(float(value))]
    lines = [c if isinstance(c, str) else ",".join(str(int(v)) for v in c) for c in codes]
    out = subprocess.run(argv, input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    return np.atleast_2d(np.loadtxt(out.stdout.splitlines(), delimiter=",")), out.stderr


def loads(n: int, seed: int, kgf: tuple[float, float] = (5.0, 50.0)) -> np.ndarray:
    """Random loads u = [F, F x, F y, S] in the thesis's units (kgf, cm)."""
    rng = np.random.default_rng(seed)
    f = rng.uniform(*kgf, n)
    x, y = rng.uniform(-4, 4, n), rng.uniform(-4, 4, n)
    s = rng.uniform(-5, 5, n)
    return np.column_stack([f, f * x, f * y, s])


LSB = 1e-6  # test vectors in 1 uV codes: quantisation 0.3 uV rms, far below anything checked


def test_agrees_with_numpy_pseudo_inverse() -> None:
    # Cholesky of the scaled normal matrix (C) against SVD pinv (numpy): a well-conditioned C (condition
    # ~8) loses ~1 digit, so 1e-9 of the load scale is rounding with margin.
    c = np.column_stack([sn.TABLE_3_2[:, :3], sn.TABLE_3_3_POSITIVE])
    u = loads(200, 1)
    codes = np.round((u @ c.T) / LSB)
    got, _ = run_tool(codes, c, lsb=LSB, cutoff=0, threshold=0)
    want = ref.estimate(c, c, codes * LSB, np.zeros(6), 0.0)
    assert np.max(np.abs(got[:, 0] - want["normal"])) < 1e-9 * 50
    assert np.max(np.abs(got[:, 1] - want["shear"])) < 1e-9 * 50
    assert np.max(np.abs(got[:, 2] - want["x"])) < 1e-9 * 4
    assert np.max(np.abs(got[:, 4] - want["residual"])) < 1e-9


@pytest.mark.parametrize("table", ["3.1", "3.2"])
def test_thesis_tables_recover_simulated_loads(table: str) -> None:
    # Table 3.1 has no shear column: the shear-only calibration of Table 3.3 (positive) completes it.
    c = (np.column_stack([sn.TABLE_3_1, sn.TABLE_3_3_POSITIVE]) if table == "3.1"
         else sn.TABLE_3_2.copy())
    u = loads(300, 2)
    noise = np.random.default_rng(3).normal(0, 2e-3, (300, 6))  # the simulated plate's 2 mV channel noise
    exact, _ = run_tool(np.round((u @ c.T) / LSB), c, lsb=LSB, cutoff=0, threshold=1.0)
    noisy, _ = run_tool(np.round((u @ c.T + noise) / LSB), c, lsb=LSB, cutoff=0, threshold=1.0)
    x, y = u[:, 1] / u[:, 0], u[:, 2] / u[:, 0]
    assert np.max(np.abs(exact[:, 0] - u[:, 0])) < 1e-3  # kgf: 1 uV codes
    assert np.max(np.hypot(exact[:, 2] - x, exact[:, 3] - y)) < 1e-3  # cm
    # Thesis 3.8: load within 0.5 kg and centre of force within 1 cm at 20 kg; with 2 mV noise the estimate
    # must meet that over 5-50 kgf (its error falls as 1/F, so the 5 kgf loads are the hard ones).
    heavy = u[:, 0] >= 20
    assert np.sqrt(np.mean((noisy[:, 0] - u[:, 0]) ** 2)) < 0.5
    assert np.sqrt(np.mean(np.hypot(noisy[heavy, 2] - x[heavy], noisy[heavy, 3] - y[heavy]) ** 2)) < 1.0


def test_direction_picks_the_pull_set_and_threshold_hides_cof() -> None:
    push = np.column_stack([sn.TABLE_3_2[:, :3], sn.TABLE_3_3_POSITIVE])
    pull = np.column_stack([sn.TABLE_3_2[:, :3], sn.TABLE_3_3_NEGATIVE])
    u = np.array([[30.0, 30.0, -15.0, 3.0], [-20.0, -20.0, 10.0, -3.0], [0.5, 0.5, 0.5, 0.0]])
    v = np.where((u[:, :1] < 0), u @ pull.T, u @ push.T)
    out, _ = run_tool(np.round(v / LSB), push, pull, lsb=LSB, cutoff=0, threshold=2.0)
    status = out[:, 5].astype(int)
    assert not status[0] & PULL and status[1] & PULL
    assert abs(out[1, 0] + 20) < 1e-3 and abs(out[1, 1] + 3) < 1e-3 and abs(out[1, 2] - 1.0) < 1e-4
    assert status[2] & COF_UNDEFINED and out[2, 2] == 0 and out[2, 3] == 0  # |F| below the threshold (3.7)


def test_singular_matrix_and_saturated_channel() -> None:
    c = np.column_stack([sn.TABLE_3_2[:, :3], np.zeros(6)])  # no shear response at all
    out, err = run_tool(["1000,1000,1000,1000,1000,1000"], c, lsb=LSB, cutoff=0)
    assert "singular" in err and out[0, 5].astype(int) & NOT_CALIBRATED and out[0, 0] == 0
    parallel = np.column_stack([sn.TABLE_3_2[:, :3], sn.TABLE_3_2[:, 0] * 2])  # shear column = 2 x normal
    _, err = run_tool(["0,0,0,0,0,0"], parallel, lsb=LSB)
    assert "push set singular" in err
    good = sn.TABLE_3_2
    out, _ = run_tool(["1000,1000,8388607,1000,1000,1000", "-"], good, lsb=LSB, cutoff=0)
    assert out[0, 5].astype(int) & SATURATED and out[0, 0] == 0
    assert out[1, 5].astype(int) & 1 and out[1, 0] == 0


def test_against_simulated_truth(session_dir: Path, manifest: Manifest) -> None:
    # The node's chain on the simulated session with the coefficients fitted from the simulated grid.
    # Budgets (the issue): centre of force 5 mm rms while |F| > 100 N, normal force 1 % of 2000 N.
    # Expected: a few N of force error (40 Hz anti-alias delay on a force rising at up to ~10 kN/s) and
    # ~1-2 mm of CoF error from the plate's non-linear, directional shear the linear model cannot hold.
    params = instrument.node_parameters(session_dir, read_setup(session_dir), 1)
    push = np.array([[params[f"push_{k}_ch{j}"] for k in ("cf", "cx", "cy", "cs")] for j in range(1, 7)])
    pull = np.array([[params[f"pull_{k}_ch{j}"] for k in ("cf", "cx", "cy", "cs")] for j in range(1, 7)])
    offsets = ",".join(repr(params[f"offset_ch{j}"]) for j in range(1, 7))
    stim = read_stimulus(session_dir / "stimulus" / "stretcher-1.csv")
    codes = np.column_stack([stim[f"ch{j}"] for j in range(1, 7)])
    argv = [str(TOOL), "--push", ",".join(repr(float(v)) for v in push.ravel()),
            "--pull", ",".join(repr(float(v)) for v in pull.ravel()),
            "--offsets", offsets, "--lsb", repr(sn.PLATE_LSB_V), "--threshold", "100"]
    text = "\n".join(",".join(str(int(v)) for v in row) for row in codes) + "\n"
    res = subprocess.run(argv, input=text, capture_output=True, text=True, check=True)
    out = np.loadtxt(res.stdout.splitlines(), delimiter=",")
    truth, _, _ = read_truth(session_dir / "truth.parquet")
    f_true = np.asarray(truth["stretcher1_normal_force_n"])
    force_rms = float(np.sqrt(np.mean((out[:, 0] - f_true) ** 2)))
    loaded = (np.abs(f_true) > 100) & ~(out[:, 5].astype(int) & COF_UNDEFINED).astype(bool)
    d = np.hypot(out[loaded, 2] - np.asarray(truth["stretcher1_cof_x_m"])[loaded],
                 out[loaded, 3] - np.asarray(truth["stretcher1_cof_y_m"])[loaded])
    cof_mm = 1e3 * float(np.sqrt(np.mean(d**2)))
    print(f"stretcher normal force rms error {force_rms:.2f} N = {100 * force_rms / instrument.FULL_SCALE_N:.3f} % "
          f"of {instrument.FULL_SCALE_N:g} N; centre of force {cof_mm:.2f} mm rms over {int(loaded.sum())} samples")
    assert force_rms < 0.01 * instrument.FULL_SCALE_N
    assert cof_mm < 5.0


def test_calibration_reports_orthogonality(session_dir: Path, tmp_path: Path) -> None:
    record = session_dir / "calibration" / "stretcher-1-grid.csv"
    assert cal_tool.main([str(record), "--out", str(tmp_path)]) == 0
    text = (tmp_path / "report.md").read_text()
    assert "column orthogonality" in text and "condition" in text and (tmp_path / "fit.png").stat().st_size > 1000
    cal = cal_tool.fit(cal_tool.read_record_any(record))
    assert cal.push.condition < cal_tool.CONDITION_MAX and np.allclose(np.diag(cal.push.cosines), 1.0)


def test_unfittable_grid_records() -> None:
    base = {"load": np.arange(4.0), "normal_kgf": np.array([5.0, 5, 5, 5]), "x_cm": np.zeros(4),
            "y_cm": np.zeros(4), "shear_kgf": np.zeros(4)}
    base.update({f"ch{j}": np.full(4, 1000.0) for j in range(1, 7)})
    with pytest.raises(cal_tool.CalibrationError, match="at least"):
        cal_tool.fit(base)
    # enough loadings, but never off-centre in y: the F y column is undetermined (singular)
    n = 40
    rng = np.random.default_rng(1)
    grid = {"load": np.arange(float(n)), "normal_kgf": np.tile([10.0, -10.0], n // 2),
            "x_cm": rng.uniform(-4, 4, n), "y_cm": np.zeros(n), "shear_kgf": np.tile([0.0, 0.0, 5.0, -5.0], n // 4)}
    grid.update({f"ch{j}": rng.normal(0, 100, n) for j in range(1, 7)})
    with pytest.raises(cal_tool.CalibrationError, match="do not determine"):
        cal_tool.fit(grid)
