"""The oarlock node's signal chain (C, through ``orac-oarlock-process``) against numpy and simulated truth,
and ``orac calibrate oarlock`` on good and bad records.

The tool runs the node's own sources (oarlock_channel.c, antialias.c, quadratic_force.c).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from orac.instruments import oarlock as instrument
from orac.instruments.oarlock import calibrate as cal_tool
from orac.instruments.oarlock import reference as ref
from orac.sim import sensors as sn
from orac.sim.output import Manifest, read_setup, read_stimulus, read_truth

TOOL = Path(__file__).resolve().parents[2] / "build" / "host" / "bin" / "orac-oarlock-process"
LSB = sn.BRIDGE_LSB_V
FS_N = instrument.FULL_SCALE_N
# Status bits (src/orac/protocol/nodes/oarlock.toml)
ABSENT, SATURATED, OUT_OF_RANGE, EXTRAPOLATED, TARING, TARE_REFUSED, NOT_CALIBRATED = 1, 2, 4, 8, 16, 32, 128


def run_tool(codes: list[str] | np.ndarray, **options: float | list[int]) -> np.ndarray:
    """Columns: force, volts, status, tare_state, c0."""
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    argv = [str(TOOL)]
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        for v in (value if isinstance(value, list) else [value]):
            argv += [flag, repr(float(v))]
    text = "\n".join(str(c) for c in codes) + "\n"
    out = subprocess.run(argv, input=text, capture_output=True, text=True, check=True)
    return np.atleast_2d(np.loadtxt(out.stdout.splitlines(), delimiter=","))


NOMINAL = {"c0": 0.05, "c1": 1.0e-3, "c2": -2.0e-8, "calibrated_max": 815.0}


def test_force_agrees_with_numpy_on_shared_vectors() -> None:
    # The node's rationalised root and the textbook eq. 2.3 differ only by rounding; with |C2| >= 1e-9 the
    # textbook form loses at most ~6 of 16 digits to cancellation, so 1e-6 N holds with margin.
    codes = np.round(np.linspace(-0.2, 2.3, 400) / LSB).astype(int)
    for c2 in (-2.0e-8, -1.0e-9, 1.0e-8):
        got = run_tool(codes, c0=0.05, c1=1e-3, c2=c2, calibrated_max=815, cutoff=0, range_min=-1e4, range_max=1e4)
        want = ref.force(codes * LSB, 0.05, 1e-3, c2)
        ok = np.isfinite(want)
        assert np.max(np.abs(got[ok, 0] - want[ok])) < 1e-6


def test_force_is_safe_as_c2_goes_to_zero() -> None:
    # At C2 = 0 the node's form is exactly linear; at C2 = 1e-18 V/N^2 the quadratic term at 2000 N is
    # 4e-12 V, i.e. 4e-9 N: the linear reference must match to 1e-6 N (no 0/0, no cancellation).
    codes = np.round(np.linspace(0.0, 2.0, 200) / LSB).astype(int)
    for c2 in (0.0, 1e-18, -1e-18):
        got = run_tool(codes, c0=0.05, c1=1e-3, c2=c2, cutoff=0, range_min=-1e4, range_max=1e4)
        assert np.all(np.isfinite(got[:, 0]))
        assert np.max(np.abs(got[:, 0] - (codes * LSB - 0.05) / 1e-3)) < 1e-6


def test_antialias_filter_agrees_with_scipy() -> None:
    # Same biquad (bilinear, pre-warped, steady-state start) in double precision: rounding only, 1e-9 V.
    rng = np.random.default_rng(4)
    t = np.arange(500) / 100.0
    volts = 0.3 + 0.25 * np.sin(2 * np.pi * 0.5 * t) + rng.normal(0, 2e-3, t.size)
    codes = np.round(volts / LSB).astype(int)
    got = run_tool(codes, **NOMINAL, cutoff=40.0)
    want = ref.antialias(codes * LSB, 100.0, 40.0)
    assert np.max(np.abs(got[:, 1] - want)) < 1e-9
    assert np.max(np.abs(got[:, 0] - ref.force(want, 0.05, 1e-3, -2e-8))) < 1e-6


def test_edges_of_the_range_are_flagged_never_valid() -> None:
    codes = [str(round(0.5 / LSB)), "0", str(2**23 - 1), str(-(2**23)), "-", str(round(0.95 / LSB)),
             str(round(2.4 / LSB))]
    out = run_tool(codes, **NOMINAL, cutoff=0, range_max=2400)
    status = out[:, 2].astype(int) & ~64  # the tool has no sweep potentiometer (sweep_absent)
    # A strongly non-linear bridge (C2 = -2e-7 V/N^2, vertex at 1.3 V): no force gives more than the vertex.
    beyond = run_tool([str(round(1.5 / LSB))], c0=0.05, c1=1e-3, c2=-2e-7, calibrated_max=815, cutoff=0)
    out[1], status[1] = beyond[0], int(beyond[0, 2]) & ~64
    assert status[0] == 0 and 440 < out[0, 0] < 470
    assert status[1] & OUT_OF_RANGE and out[1, 0] == 0  # beyond the vertex: no real root
    assert status[2] & SATURATED and out[2, 0] == 0  # positive rail: overloaded bridge
    assert status[3] & SATURATED and out[3, 0] == 0  # negative rail: disconnected bridge
    assert status[4] & ABSENT and out[4, 0] == 0
    assert status[5] & EXTRAPOLATED and not status[5] & OUT_OF_RANGE  # above the calibrated 815 N, still valid
    assert status[6] & OUT_OF_RANGE and out[6, 0] == 0  # 2475 N: above a 2400 N range


def test_refused_calibration_flags_every_sample() -> None:
    out = run_tool([str(round(0.3 / LSB))] * 3, c0=0.05, c1=1e-3, c2=-1e-6, calibrated_max=815)  # falls above 500 N
    assert np.all(out[:, 2].astype(int) & NOT_CALIBRATED) and np.all(out[:, 0] == 0)


def _drifted_session(drift_v: float, seconds: float = 20.0) -> tuple[np.ndarray, np.ndarray, sn.Bridge]:
    """2 s unloaded (oar at rest), then a rowing force; the offset has drifted by drift_v since calibration."""
    rng = np.random.default_rng(11)
    t = np.arange(round(seconds * 100)) / 100.0
    stroke = np.clip(np.sin(2 * np.pi * 0.5 * (t - 2.0)), 0, None) ** 2 * 700.0
    force = np.where(t < 2.0, 0.0, stroke)
    bridge = sn.Bridge(0.05 + drift_v, 1e-3, -2e-8, 0.0, 2e-4, LSB, 0.0, 0.0)
    return bridge.read(force, t, rng), force, bridge


def test_tare_removes_offset_drift_to_the_noise_floor() -> None:
    codes, force, bridge = _drifted_session(drift_v=0.02)  # 20 mV: 20 N of drift, days of it in the thesis (2.5)
    calibration = {"c0": 0.05, "c1": 1e-3, "c2": -2e-8, "calibrated_max": 815.0}
    untared = run_tool(codes, **calibration, cutoff=0)
    tared = run_tool(codes, **calibration, cutoff=0, tare_at=[0], tare_window=50)
    assert tared[49, 3] == 2 and tared[0, 2].astype(int) & TARING  # done after its 50-sample window
    expected_c0 = ref.tare(codes[:50] * LSB, 0.05, 1e-3, -2e-8, 100.0, 20.0)
    assert expected_c0[0] and abs(tared[-1, 4] - expected_c0[1]) < 1e-12
    rest = slice(60, 200)  # still unloaded after the tare
    noise_n = bridge.noise_v / 1e-3
    # Noise floor: the tare's mean of 50 readings has sd noise/sqrt(50) = 0.03 N; 4 sd bounds its offset.
    assert abs(np.mean(tared[rest, 0])) < 4 * noise_n / np.sqrt(50) + LSB / 1e-3
    assert abs(np.mean(untared[rest, 0]) - 20.0) < 0.5  # without the tare the drift is all there
    loaded = force > 100
    assert np.sqrt(np.mean((tared[loaded, 0] - force[loaded]) ** 2)) < 1.0


def test_tare_under_load_is_refused() -> None:
    codes, _force, _ = _drifted_session(drift_v=0.0)
    out = run_tool(codes, **NOMINAL, cutoff=0, tare_at=[250], tare_window=50)  # 2.5 s: mid-drive
    states = out[:, 3].astype(int)
    assert 3 in states  # refused: the oar was loaded
    first = int(np.flatnonzero(states == 3)[0])
    assert out[first, 2].astype(int) & TARE_REFUSED
    assert np.all(out[:, 4] == 0.05)  # C0 untouched


def test_against_simulated_truth(session_dir: Path, manifest: Manifest) -> None:
    # The node's chain on the simulated session with the calibration fitted from the simulated rig.
    # Budget: 1 % of the 2500 N full scale (the issue); expected ~4 N, mostly the anti-alias filter's
    # 5.6 ms group delay on a force rising at up to ~5000 N/s, plus 0.2 N noise and ~0.2 N of fit error.
    params = instrument.calibration_for(session_dir, read_setup(session_dir), 1)
    codes = read_stimulus(session_dir / "stimulus" / "oarlock-1.csv")["bridge_code"]
    out = run_tool(codes, c0=params["c0"], c1=params["c1"], c2=params["c2"],
                   calibrated_max=params["calibrated_force_max"])
    truth, _, _ = read_truth(session_dir / "truth.parquet")
    err = out[:, 0] - np.asarray(truth["oarlock1_pin_force_n"])
    rms = float(np.sqrt(np.mean(err**2)))
    print(f"oarlock pin force rms error {rms:.2f} N = {100 * rms / FS_N:.3f} % of {FS_N:g} N")
    assert rms < 0.01 * FS_N
    assert not np.any(out[:, 2].astype(int) & (ABSENT | SATURATED | OUT_OF_RANGE))


def test_calibration_fit_reports_and_recovers_the_sensor(session_dir: Path, manifest: Manifest,
                                                         tmp_path: Path) -> None:
    rig = manifest.parameters["rigging"]
    record = session_dir / "calibration" / "oarlock-1-rig.csv"
    code = cal_tool.main([str(record), "--oar-length", str(rig["oar_length_m"]), "--inboard", str(rig["inboard_m"]),
                          "--out", str(tmp_path)])
    assert code == 0
    text = (tmp_path / "report.md").read_text()
    assert "hysteresis" in text and "repeatability" in text and (tmp_path / "fit.png").stat().st_size > 1000
    truth = manifest.parameters["instances"]["oarlock-1"]
    fit = cal_tool.fit(cal_tool.read_record(record), cal_tool.lever_ratio_from_geometry(rig["oar_length_m"],
                                                                                        rig["inboard_m"]))
    # C1 within 0.1 %, C2 within 5 %: 19 levels of 250 readings with 0.2 mV noise and the rig's drift.
    assert abs(fit.c1_v_per_n / truth["c1_v_per_n"] - 1) < 1e-3
    assert abs(fit.c2_v_per_n2 / truth["c2_v_per_n2"] - 1) < 0.05
    assert fit.residual_rms_n < 1.0


def _record(levels: list[tuple[float, float]], per_level: int = 20) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(2)
    rows = [(i, m, round(v / LSB + rng.normal(0, 50))) for i, (m, v) in enumerate(levels) for _ in range(per_level)]
    a = np.array(rows, dtype=float)
    return {"level": a[:, 0], "mass_kg": a[:, 1], "bridge_code": a[:, 2]}


def test_unfittable_records_give_clear_errors() -> None:
    with pytest.raises(cal_tool.CalibrationError, match="at least 4"):
        cal_tool.fit(_record([(0.7, 0.07), (10.0, 0.35), (20.0, 0.64)]), 3.0)
    with pytest.raises(cal_tool.CalibrationError, match="non-monotonic"):
        cal_tool.fit(_record([(0.7, 0.07), (5.0, 0.20), (10.0, 0.15), (15.0, 0.49), (20.0, 0.64)]), 3.0)
    saturated = _record([(0.7, 0.07), (5.0, 0.2), (10.0, 0.35), (15.0, 0.49)])
    saturated["bridge_code"][-1] = 2**23 - 1
    with pytest.raises(cal_tool.CalibrationError, match="rail"):
        cal_tool.fit(saturated, 3.0)


def test_cli_refuses_with_a_message(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "few.csv"
    path.write_text("level,mass_kg,bridge_code\n0,1,1000\n0,1,1001\n1,2,2000\n1,2,2001\n")
    assert cal_tool.main([str(path), "--lever-ratio", "3"]) == 1
    assert "distinct load level" in capsys.readouterr().err
