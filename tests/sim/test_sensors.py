"""Sensor-error statistics measured on generated stimulus match their configuration."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from orac.sim import sensors as sn
from orac.sim.scenario import Session, simulate


def _stim(s: Session, path: str, column: str) -> np.ndarray:
    return np.asarray(s.stimulus[path][1][column][0])


def _truth(s: Session, name: str) -> np.ndarray:
    return np.asarray(s.truth[name].values, dtype=float)


def _bridge(inst: dict[str, Any]) -> sn.Bridge:
    return sn.Bridge(**inst)


def _triad(d: dict[str, Any], bits: int = 16) -> sn.Triad:
    return sn.Triad(np.array(d["axes_in_enclosure"]), np.array(d["gains"]), np.array(d["offsets"]),
                    np.array(d["enclosure_in_mount"]), d["noise"], d["lsb"], bits)  # fmt: skip


def _variance_ok(residual: np.ndarray, expected: float, k: float = 5.0) -> bool:
    n = residual.size
    return bool(abs(residual.var() - expected) < k * expected * np.sqrt(2.0 / n))


def test_oarlock_bridge_noise_and_quadratic_response(single_minute: Session) -> None:
    s = single_minute
    b = _bridge(s.manifest.parameters["instances"]["oarlock-1"])
    codes = _stim(s, "stimulus/oarlock-1.csv", "bridge_code")
    v_ideal = b.voltage(_truth(s, "oarlock1_pin_force_n"), _truth(s, "t_s"))
    residual = codes * b.lsb_v - v_ideal
    assert abs(residual.mean()) < 5 * b.noise_v / np.sqrt(residual.size)
    assert _variance_ok(residual, b.noise_v**2 + b.lsb_v**2 / 12)
    # Eq. 2.3 with the positive root recovers the pin force to the noise level.
    c = b.c0_v + b.drift_v_per_s * _truth(s, "t_s") - codes * b.lsb_v
    f = (-b.c1_v_per_n + np.sqrt(b.c1_v_per_n**2 - 4 * c * b.c2_v_per_n2)) / (2 * b.c2_v_per_n2)
    assert np.std(f - _truth(s, "oarlock1_pin_force_n")) < 2 * b.noise_v / b.c1_v_per_n


def test_oarlock_drift_rate_and_quantisation() -> None:
    drift = 2e-5  # V/s, exaggerated so that a short session measures it
    suite = sn.SensorSuite(bridge=sn.BridgeConfig(drift_v_per_s=drift))
    s = simulate("steady", "1x", seconds=20.0, seed=8, suite=suite, calibration=False)
    b = _bridge(s.manifest.parameters["instances"]["oarlock-1"])
    t = _truth(s, "t_s")
    f = _truth(s, "oarlock1_pin_force_n")
    codes = _stim(s, "stimulus/oarlock-1.csv", "bridge_code")
    residual = codes * b.lsb_v - (b.c0_v + b.c1_v_per_n * f + b.c2_v_per_n2 * f**2)
    slope, _ = np.polyfit(t, residual, 1)
    se = b.noise_v / (np.std(t) * np.sqrt(t.size))
    assert abs(slope - drift) < 4 * se
    # Quantisation alone (no noise): the error is uniform within half an LSB, variance LSB^2/12.
    quiet = sn.Bridge(b.c0_v, b.c1_v_per_n, b.c2_v_per_n2, 0.0, 0.0, 1e-3, 0.0, 0.0)
    ramp = np.linspace(0.0, 1500.0, 5000)
    v = quiet.voltage(ramp, ramp * 0)
    q = quiet.read(ramp, ramp * 0, np.random.default_rng(0)) * quiet.lsb_v - v
    assert np.max(np.abs(q)) <= quiet.lsb_v / 2 + 1e-12
    assert _variance_ok(q, quiet.lsb_v**2 / 12)


def test_hung_mass_calibration_recovers_the_quadratic(single_minute: Session) -> None:
    s = single_minute
    b = _bridge(s.manifest.parameters["instances"]["oarlock-1"])
    rig = b.calibration_rig(np.random.default_rng(1))
    assert rig["mass_kg"].min() == pytest.approx(0.7) and rig["mass_kg"].max() == pytest.approx(27.7)
    volts = rig["bridge_code"] * b.lsb_v - b.drift_v_per_s * rig["t_s"]
    _c2, c1, c0 = np.polyfit(rig["lock_force_n"], volts, 2)
    assert c1 == pytest.approx(b.c1_v_per_n, rel=1e-3)
    assert c0 == pytest.approx(b.c0_v, abs=1e-4)


def test_seat_encoder_quantisation(single_minute: Session) -> None:
    s = single_minute
    scale = s.manifest.parameters["encoder_scale_m"]
    counts = _stim(s, "stimulus/seat-1.csv", "encoder_counts")
    pos = _truth(s, "seat1_position_m")
    assert np.all(counts * scale <= pos + 1e-12) and np.all(pos < (counts + 1) * scale)


def test_boat_accelerometer_noise_bias_and_gravity(single_minute: Session) -> None:
    s = single_minute
    tri = _triad(s.manifest.parameters["instances"]["boat-1"]["accelerometer"])
    a, pitch, hz = _truth(s, "boat_accel_m_s2"), _truth(s, "boat_pitch_rad"), _truth(s, "boat_heave_accel_m_s2")
    g = 9.80665
    f = np.column_stack(
        [a * np.cos(pitch) + (hz + g) * np.sin(pitch), 0 * a, -a * np.sin(pitch) + (hz + g) * np.cos(pitch)]
    )
    codes = np.column_stack([_stim(s, "stimulus/boat-1.csv", f"acc_{ax}") for ax in "xyz"])
    residual = codes * tri.lsb - tri.ideal(f)
    for j in range(3):
        assert abs(residual[:, j].mean()) < 5 * tri.noise / np.sqrt(residual.shape[0])
        assert _variance_ok(residual[:, j], tri.noise**2 + tri.lsb**2 / 12)
    # The bias is what is left at zero motion: mean reading minus the mean physical input.
    bias_x = (codes[:, 0] * tri.lsb).mean() - f[:, 0].mean()
    assert abs(bias_x - tri.offsets[0]) < 0.05 + 0.03 * abs(f[:, 0].mean())
    # Gravity: the vertical axis reads about +g, and pitch puts g sin(pitch) into the surge axis.
    assert (codes[:, 2] * tri.lsb).mean() == pytest.approx(g, abs=0.5)
    assert np.ptp(pitch) > 1e-3


def test_impeller_missing_pulses() -> None:
    p_miss = 0.05
    suite = sn.SensorSuite(impeller=sn.ImpellerConfig(missing_pulse_probability=p_miss))
    s = simulate("steady", "1x", seconds=30.0, seed=9, suite=suite, calibration=False)
    cfg = suite.impeller
    d = _truth(s, "boat_water_distance_m")
    ideal = np.floor((d - d[0]) * cfg.gain / cfg.metres_per_pulse)
    pulses = _stim(s, "stimulus/boat-1.csv", "impeller_pulses")
    n = ideal[-1]
    missed = (n - pulses[-1]) / n
    assert abs(missed - p_miss) < 4 * np.sqrt(p_miss * (1 - p_miss) / n)
    assert np.all(np.diff(pulses) >= 0)


def test_impeller_reads_speed_through_the_water() -> None:
    s = simulate("steady", "1x", seconds=10.0, seed=9, current_m_s=-0.5, calibration=False)
    over_ground = _truth(s, "boat_distance_m")[-1]
    through_water = _truth(s, "boat_water_distance_m")[-1]
    assert through_water - over_ground == pytest.approx(0.5 * _truth(s, "t_s")[-1], rel=1e-6)


def test_heart_beats_and_rr_variability(single_minute: Session) -> None:
    s = single_minute
    count = _stim(s, "stimulus/hr-1.csv", "beat_count")
    age = _stim(s, "stimulus/hr-1.csv", "last_beat_age_us")
    t = _truth(s, "t_s")
    new = np.flatnonzero(np.diff(count) > 0) + 1
    beats = t[new] - age[new] * 1e-6
    true_beats = np.array(s.manifest.parameters["instances"]["hr-1"]["beats_s"])
    inside = true_beats[(true_beats > t[0]) & (true_beats <= t[-1])]
    np.testing.assert_allclose(beats, inside[: beats.size], atol=1e-6)
    rr = np.diff(beats)
    cfg = sn.HeartConfig()
    bpm = 60 / rr.mean()
    assert 150 < bpm < 200  # race pace
    expected = cfg.rr_sd_s**2 + cfg.stroke_coupling_s**2 / 2
    inflation = (1 + cfg.rr_ar**2) / (1 - cfg.rr_ar**2)
    assert abs(rr.var() - expected) < 4 * expected * np.sqrt(2 * inflation / rr.size)


def _calibrate_412(
    readings: np.ndarray, placement: np.ndarray, turn: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reference implementation of thesis 4.10.2 (eq. 4.102-4.110): per axis, offsets, relative
    gains and unit axis directions in the enclosure frame."""
    a = np.array([[1, 1, 1, 1], [-1, -1, 1, 1], [1, -1, -1, 1], [-1, 1, -1, 1]], dtype=float)
    offsets, norms, units = np.zeros(3), np.zeros(3), np.zeros((3, 3))
    for i in range(3):
        d = []
        for e in range(3):
            c = np.array([readings[(placement == e) & (turn == r), i].mean() for r in range(4)])
            d.append(np.linalg.solve(a, c))
        offsets[i] = np.mean([x[3] for x in d])
        # Rows a, b, c of eq. 4.106 (columns f_x, f_y, f_z).
        m = np.array([[d[0][0], d[1][1], d[2][2]], [d[2][0], d[0][1], d[1][2]], [d[1][0], d[2][1], d[0][2]]])
        norms[i] = sum(np.linalg.norm(m[:, k]) for k in range(3))  # eq. 4.107
        s = m.sum(axis=1)
        units[i] = s / np.linalg.norm(s)  # eq. 4.110
    return offsets, norms / norms[0], units


@pytest.mark.parametrize("cluster", ["oar_mag", "rig_mag", "oar_acc", "rig_acc"])
def test_twelve_orientation_calibration_recovers_axes(single_minute: Session, cluster: str) -> None:
    s = single_minute
    cols, _ = s.calibration["calibration/oarangle-1-12orient.csv"]
    inst = s.manifest.parameters["instances"]["oarangle-1"][cluster]
    tri = _triad(inst)
    readings = np.column_stack([cols[f"{cluster}_{ax}"] for ax in "xyz"]) * tri.lsb
    offsets, gains, units = _calibrate_412(readings, cols["placement"], cols["turn"])
    field = 57.0 if "mag" in cluster else 9.80665
    np.testing.assert_allclose(offsets, tri.offsets, atol=0.01 * field)
    np.testing.assert_allclose(gains, tri.gains / tri.gains[0], rtol=4e-3)
    for i in range(3):
        assert np.degrees(np.arccos(np.clip(units[i] @ tri.axes[i], -1, 1))) < 0.5
    # The axes are measurably non-orthogonal, by the configured amount.
    for i, j in ((0, 1), (0, 2), (1, 2)):
        true = np.degrees(np.arccos(tri.axes[i] @ tri.axes[j]))
        found = np.degrees(np.arccos(units[i] @ units[j]))
        assert abs(found - true) < 0.5


def test_nonorthogonality_spread_matches_configuration() -> None:
    cfg = sn.MAG
    rng = np.random.default_rng(4)
    dev = []
    for _ in range(400):
        tri = sn.Triad.draw(cfg, rng)
        dev += [np.degrees(np.arccos(np.clip(tri.axes[i, i], -1, 1))) for i in range(3)]
    # Each axis is tilted from nominal by a 2-D normal angle with sd/sqrt(2) per component:
    # the mean squared tilt is sd^2.
    ms = np.mean(np.square(dev))
    assert ms == pytest.approx(cfg.nonorthogonality_deg**2, rel=0.1)


def test_attitude_clusters_see_the_configured_earth_field_and_rotation_term(single_minute: Session) -> None:
    s = single_minute
    b = np.column_stack([_truth(s, f"oar1_loom_field_{ax}_ut") for ax in "xyz"])
    suite = sn.SensorSuite()
    assert np.allclose(np.linalg.norm(b, axis=1), suite.earth_field_ut)
    np.column_stack([_truth(s, f"oar1_loom_specific_force_{ax}_m_s2") for ax in "xyz"])
    # Back in the rigger frame (through the truth angles) the field dips by the configured angle:
    # it points upward at Christchurch (negative inclination).
    from orac.sim.scenario import oar_rotation

    side = -1  # oar 1 of a single is the starboard (bow-side) scull
    rot = oar_rotation(side, _truth(s, "oar1_sweep_rad"), _truth(s, "oar1_tilt_rad"), _truth(s, "oar1_feather_rad"))
    b_rig = np.einsum("nij,nj->ni", rot, b)
    dip = np.degrees(np.arcsin(-b_rig[:, 2] / np.linalg.norm(b_rig, axis=1)))
    assert np.allclose(dip, suite.earth_dip_deg, atol=0.5)  # pitch is a fraction of a degree
    w = np.column_stack([_truth(s, f"oar1_omega_{ax}_rad_s") for ax in "xyz"])
    # Rotational term (4.67-4.68): bounded by (|w_dot| + |w|^2) |r| (4.83).
    wd = np.column_stack([_truth(s, f"oar1_omega_dot_{ax}_rad_s2") for ax in "xyz"])
    r = np.linalg.norm(suite.loom_cluster_m)
    bound = (np.linalg.norm(wd, axis=1) + np.linalg.norm(w, axis=1) ** 2) * r
    assert np.max(bound) > 0.5  # the term is there to be handled


def test_foot_plate_calibration_and_directional_shear(single_minute: Session) -> None:
    s = single_minute
    grid, _ = s.calibration["calibration/stretcher-1-grid.csv"]
    inst = s.manifest.parameters["instances"]["stretcher-1"]
    lsb = inst["lsb_v"]
    v = np.column_stack([grid[f"ch{j}"] for j in range(1, 7)]) * lsb - np.array(inst["offsets_v"])
    normal = grid["shear_kgf"] == 0
    fm = np.column_stack([grid["normal_kgf"], grid["normal_kgf"] * grid["x_cm"], grid["normal_kgf"] * grid["y_cm"]])
    c = np.linalg.lstsq(fm[normal], v[normal], rcond=None)[0].T  # eq. 3.16, per channel
    np.testing.assert_allclose(c, inst["c_normal_v_per_kgf"], atol=2e-5)
    # The shear response differs with the sense of the load (Table 3.3).
    pure = (grid["normal_kgf"] == 0) & (grid["shear_kgf"] != 0)
    pos, neg = pure & (grid["shear_kgf"] > 0), pure & (grid["shear_kgf"] < 0)
    slope_pos = np.linalg.lstsq(grid["shear_kgf"][pos][:, None], v[pos], rcond=None)[0][0]
    slope_neg = np.linalg.lstsq(grid["shear_kgf"][neg][:, None], v[neg], rcond=None)[0][0]
    assert np.sign(slope_pos[3]) != np.sign(slope_neg[3])  # channel 4: +0.0137 vs -0.0083


def test_foot_plate_noise(single_minute: Session) -> None:
    s = single_minute
    inst = s.manifest.parameters["instances"]["stretcher-1"]
    plate = sn.FootPlate(np.array(inst["c_normal_v_per_kgf"]), np.array(inst["c_shear_positive"]),
                         np.array(inst["c_shear_negative"]), inst["shear_nonlinearity"], np.array(inst["offsets_v"]),
                         inst["noise_v"], inst["lsb_v"])  # fmt: skip
    g = 9.80665
    v = plate.voltage(_truth(s, "stretcher1_normal_force_n") / g, _truth(s, "stretcher1_cof_x_m") * 100,
                      _truth(s, "stretcher1_cof_y_m") * 100, _truth(s, "stretcher1_shear_force_n") / g)  # fmt: skip
    codes = np.column_stack([_stim(s, "stimulus/stretcher-1.csv", f"ch{j}") for j in range(1, 7)])
    residual = codes * plate.lsb_v - v
    for j in range(6):
        assert _variance_ok(residual[:, j], plate.noise_v**2 + plate.lsb_v**2 / 12)
