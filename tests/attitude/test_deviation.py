"""The rigger's magnetic deviation in the mount alignment (calibrate.align_mounts, RIGGER_SPLIT).

The boat iron that the compass swing cannot see turns the field the rigger cluster's magnetometer reads (the
soft iron's rotation about the vertical, compass coefficient A, and its vertical rows); the accelerometer in the
same enclosure is not turned. One mounting rotation fitted to both carried that turn into the accelerometer,
where it tilts gravity and misdirects the boat's surge acceleration, and the filter turned it into sweep
(docs/field.md, "The rigger's iron"). Here a known deviation is injected into the rigger magnetometer of an
ideal-field session (tuning seed 23), through the node's own calibrated frame, into both the mount record and
the rowing stimulus. A turn of the field's dip (about the horizontal normal to its horizontal part) is what the
poses can separate: the split alignment must give the accelerometer the matrix it has without the injection,
give the magnetometer back the field the loom cluster predicts, and leave the sweep as it is without the
injection. A turn about the vertical (A itself) looks at rest exactly like the enclosure's yaw: the accelerometer
takes it (what the calibration reports it cannot observe).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from orac.instruments import oarangle
from orac.instruments.oarangle import calibrate as cal
from orac.sim import field as fx
from orac.sim import scenario
from orac.sim.output import read_setup, read_stimulus, read_truth

DIP_DEG, HEADING_DEG = 1.0, 2.0  # the injected turns: of the field's dip, and about the vertical
OAR = 1


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("deviation")
    ideal = fx.Field.build("ideal", [])
    scenario.write_session(out, scenario.simulate("steady", "1x", 15.0, 30.0, 100.0, 23, field=ideal))
    return out


def _bench(d: Path) -> dict[str, float | int]:
    return cal.calibrate(cal.read_record(d / "calibration" / f"oarangle-{OAR}-12orient.csv"), calibration_id=OAR)[0]


def _turn(kind: str, field: np.ndarray) -> np.ndarray:
    """The injected rotation (rigger frame): ``dip`` about the horizontal normal to the field's horizontal part,
    ``heading`` about the vertical."""
    if kind == "heading":
        return cal._expm(np.radians(HEADING_DEG) * np.array([0.0, 0.0, 1.0]))
    axis = np.cross([0.0, 0.0, 1.0], field)
    return cal._expm(np.radians(DIP_DEG) * axis / np.linalg.norm(axis))


def _inject(codes: dict[str, np.ndarray], bench: dict[str, float | int], c_rig: np.ndarray,
            turn: np.ndarray) -> dict[str, np.ndarray]:
    """The rigger magnetometer's raw codes with ``turn`` applied in the rigger frame (through the bench
    calibration and the enclosure's rotation), rounded to codes as the sensor would."""
    m, off = cal._triad_matrix(bench, "rigger_magnetometer")
    to_rig = c_rig @ m
    raw = np.column_stack([codes[f"rig_mag_{a}"] for a in "xyz"]) * cal.MAG_LSB_UT
    moved = off + (raw - off) @ (np.linalg.inv(to_rig) @ turn @ to_rig).T
    out = dict(codes)
    for j, a in enumerate("xyz"):
        out[f"rig_mag_{a}"] = np.round(moved[:, j] / cal.MAG_LSB_UT)
    return out


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(a @ b.T) - 1) / 2, -1, 1))))


def _field(params: dict[str, float | int], codes: dict[str, np.ndarray]) -> np.ndarray:
    """The rigger magnetometer's mean field direction over the record, as ``params`` calibrate it."""
    m, off = cal._triad_matrix(params, "rigger_magnetometer")
    raw = np.column_stack([codes[f"rig_mag_{a}"] for a in "xyz"]).mean(axis=0) * cal.MAG_LSB_UT
    v = m @ (raw - off)
    out: np.ndarray = v / np.linalg.norm(v)
    return out


def _fits(session: Path, kind: str) -> dict[str, Any]:
    bench = _bench(session)
    mount = cal.read_mount_record(session / "calibration" / f"oarangle-{OAR}-mount.csv")
    clean, clean_report = cal.align_mounts(mount, bench)
    turn = _turn(kind, _field(clean, mount))
    injected_mount = _inject(mount, bench, np.array(clean_report["rigger_mount"]), turn)
    moved, moved_report = cal.align_mounts(injected_mount, bench)
    return {"bench": bench, "clean": clean, "clean_report": clean_report, "moved": moved, "turn": turn,
            "moved_report": moved_report, "injected_mount": injected_mount, "mount": mount}  # fmt: skip


def test_a_dip_deviation_leaves_the_accelerometer_and_is_taken_out_of_the_magnetometer(session: Path) -> None:
    """Numpy reference: the accelerometer's aligned matrix is the one without the injection, the magnetometer's
    calibrated field is the one without it, and the report shows the injected dip. Measured (seed 23, oar 1):
    accelerometer 0.006 deg apart, field 0.0004, reported dip change 1.0036 deg for 1.0; tolerances 0.01 deg
    (the loom cluster's rotation from the common fit moves a little with the injection) and 0.01 deg."""
    f = _fits(session, "dip")
    m_acc = {k: cal._triad_matrix(f[k], "rigger_accelerometer")[0] for k in ("clean", "moved")}
    acc_apart = _angle_deg(m_acc["moved"] @ np.linalg.inv(m_acc["clean"]), np.eye(3))
    clean_field, moved_field = _field(f["clean"], f["mount"]), _field(f["moved"], f["injected_mount"])
    apart = float(np.degrees(np.arccos(np.clip(clean_field @ moved_field, -1, 1))))
    dips = [f[k]["rigger_magnetometer_deviation_deg"]["dip"] for k in ("clean_report", "moved_report")]
    print(f"\naccelerometer {acc_apart:.4f} deg apart; magnetometer's field {apart:.4f} deg apart; reported dip "
          f"{dips[0]:+.4f} -> {dips[1]:+.4f} deg")
    assert acc_apart < 0.01
    assert apart < 0.01
    assert abs(abs(dips[1] - dips[0]) - DIP_DEG) < 0.01
    # the common fit carries part of it into both triads (what the split takes out of the accelerometer)
    assert _angle_deg(np.array(f["moved_report"]["rigger_mount"]), np.array(f["clean_report"]["rigger_mount"])) > 0.2


def test_a_heading_deviation_is_not_observable_at_rest(session: Path) -> None:
    """A turn about the vertical is, at rest, the enclosure's yaw: the accelerometer takes it with the
    magnetometer (its change undoes that turn, within 0.01 deg; measured below)."""
    f = _fits(session, "heading")
    m_acc = {k: cal._triad_matrix(f[k], "rigger_accelerometer")[0] for k in ("clean", "moved")}
    off = _angle_deg(m_acc["moved"] @ np.linalg.inv(m_acc["clean"]), f["turn"].T)  # undoing the field's turn
    print(f"\naccelerometer's change {off:.4f} deg from the injected turn about the vertical")
    assert off < 0.01


def test_the_injected_deviation_costs_no_sweep(session: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """End to end on the numpy reference of the node's filter: the injected dip deviation in the mount record
    and in the rowing stimulus, aligned with the split, leaves the sweep error as it is without the injection;
    with one rotation for both triads (the previous alignment) it costs sweep. Measured (seed 23, oar 1, 15 s):
    clean 0.2153 deg RMS, injected and split 0.2153, injected with one rotation 1.14 (a 1 deg dip turn half
    carried into gravity, made sweep by the inclination). Tolerances: split within 0.02 deg of the clean figure
    (the rounding of the injected codes), one rotation at least 0.5 deg worse (half the measured cost)."""
    f = _fits(session, "dip")
    setup = read_setup(session)
    base = oarangle.node_parameters(session, setup, OAR)
    stim_path = session / "stimulus" / f"oarangle-{OAR}.csv"
    injected_stim = _inject(read_stimulus(stim_path), f["bench"], np.array(f["clean_report"]["rigger_mount"]),
                            f["turn"])
    real_read = read_stimulus

    def sweep_rms(params: dict[str, float | int], injected: bool) -> float:
        monkeypatch.setattr("orac.instruments.oarangle.read_stimulus",
                            (lambda p: injected_stim if Path(p) == stim_path else real_read(p)) if injected
                            else real_read)  # fmt: skip
        est = oarangle.offline_angles(session, OAR, params)
        t, _u, _ = read_truth(session / "truth.parquet")
        e = est[:, 0] - t[f"oar{OAR}_sweep_deg"][: len(est)]
        return float(np.sqrt(np.mean(e[round(oarangle.SETTLE_S * 100):] ** 2)))

    def with_mount(mount_params: dict[str, float | int]) -> dict[str, float | int]:
        p = dict(base)
        p.update({k: v for k, v in mount_params.items() if k.startswith(("rigger_", "loom_"))})
        return p

    clean = sweep_rms(with_mount(f["clean"]), injected=False)
    split = sweep_rms(with_mount(f["moved"]), injected=True)
    monkeypatch.setattr(cal, "RIGGER_SPLIT", False)
    common, _r = cal.align_mounts(f["injected_mount"], f["bench"])
    one = sweep_rms(with_mount(common), injected=True)
    print(f"\nsweep RMS deg: clean {clean:.4f}, injected and split {split:.4f}, injected with one rotation {one:.4f}")
    assert abs(split - clean) < 0.02
    assert one > clean + 0.5
