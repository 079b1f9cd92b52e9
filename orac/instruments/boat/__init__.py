"""The boat node and the gateway's ``motion`` stream in the demo, judged against truth.

Node configuration as a crew would set it (``orac calibrate boat``): the
impeller constant from a surveyed 500 m course rowed in still water before
the session (``calibration/boat-1-course.csv``: the same crew and impeller,
30 spm), the accelerometer's tilt from 10 s recorded at rest on the water
(``calibration/boat-1-rest.csv``).

Figures (``orac demo --json``), each beside the single-sensor estimate it improves on:
``boat_velocity_rms_error_m_s`` (fused) vs ``boat_velocity_rms_error_impeller_only_m_s``
and ``boat_velocity_rms_error_accel_only_m_s``; ``boat_distance_error_pct`` (fused) vs
``boat_distance_error_impeller_only_pct`` (c x pulses) and ``..._accel_only_pct``;
``com_velocity_rms_error_m_s`` (eq. 5.37 against the simulator's system centre of mass);
``boat_velocity_through_water_rms_error_m_s``: the fused velocity against the hull's speed through the
water, which is what an impeller and an accelerometer can see (the current is invisible to both; the
truth of the other figures is over ground).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from orac.instruments.boat.calibrate import impeller_constant, rest_tilt
from shore.subscriber import load_samples
from sim.output import Manifest, read_truth

KIND = "boat"
# The live filter starts from v = 0 and needs ~5 s (two strokes of impeller pulses, against the
# impeller's missed-pulse noise) to converge; it flags those samples "settling" (gateway/fusion.py).
# The RTS-smoothed figure (recorded sessions) is counted after 2 s.
SETTLE_S = 5.0
SMOOTHED_SETTLE_S = 2.0


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def node_parameters(user_dir: Path, setup: dict[str, Any], instance: int) -> dict[str, float | int]:
    from orac.records import read_columns

    course = read_columns(user_dir / "calibration" / f"boat-{instance}-course.csv", ("course_m", "pulses"))
    rest = read_columns(user_dir / "calibration" / f"boat-{instance}-rest.csv", ("acc_x", "acc_y", "acc_z"))
    codes = np.column_stack([rest[f"acc_{a}"] for a in "xyz"])
    return {"impeller_constant": impeller_constant(float(course["course_m"][0]), int(course["pulses"][0])),
            "mounting_tilt": rest_tilt(codes), "tilt_time_constant": 0.0,
            "sample_period": round(1e6 / float(setup["sample_rate_hz"]))}


def _series(rows: list[dict[str, Any]], key: str, lag: int = 0) -> tuple[np.ndarray, np.ndarray]:
    idx = np.array([int(r["seq"]) - 1 - lag for r in rows if key in r["values"]], dtype=np.int64)
    val = np.array([float(r["values"][key]) for r in rows if key in r["values"]])
    return idx, val


def _smoothed_velocity(shore_dir: Path, manifest: Manifest) -> np.ndarray | None:
    """The recorded session's boat velocity, forward filter + RTS smoother (gateway.fusion.smooth),
    rebuilt from the stored boat and seat samples."""
    from gateway.assembler import NodeSample, Record
    from gateway.config import GatewayConfig, NodeConfig
    from gateway.fusion import V, processor_for, smooth

    boat_rows = load_samples(shore_dir, "boat1")
    if not boat_rows:
        return None
    config = GatewayConfig("replay", manifest.sample_rate_hz, shore_dir, nodes=(NodeConfig("boat", 1, 0x10),))
    proc = processor_for(config, record_history=True)
    if proc is None:
        return None
    for r in boat_rows:
        rec = Record(int(r["seq"]), int(r["sync_counter"]), float(r["t"]), missing=list(r.get("missing", [])))
        if r.get("values"):
            rec.samples["boat1"] = NodeSample("boat1", dict(r["values"]))
        proc.process(rec)
    states = smooth(proc)
    first = int(boat_rows[0]["seq"]) - 1
    velocity = np.full(first + len(states), np.nan)
    velocity[first:] = states[:, V]
    return velocity


def evaluate(shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]:
    truth, _units, _ = read_truth(sim_dir / "truth.parquet")
    fs = manifest.sample_rate_hz
    dt = 1.0 / fs
    out: dict[str, Any] = {}
    raw = [r for r in load_samples(shore_dir, "boat1") if r.get("valid")]
    out["boat_samples_valid"] = len(raw)
    v_true = np.asarray(truth["boat_velocity_m_s"])
    d_true = np.asarray(truth["boat_distance_m"])
    settle = round(SETTLE_S * fs)
    # single-sensor estimates from the node's own values
    if raw:
        idx, dist = _series(raw, "distance")
        _, acc = _series(raw, "surge_acceleration")
        span = d_true[idx[-1]] - d_true[idx[0]]
        out["boat_distance_error_impeller_only_pct"] = float(100 * ((dist[-1] - dist[0]) - span) / span)
        # impeller only: the same model without the accelerometer (the best one can do with it alone)
        from gateway.fusion import H_IMPELLER, BoatFilter, MotionSettings

        f = BoatFilter(MotionSettings(), dt, with_current=False)
        f.start(float(dist[0]))
        v_imp = [0.0]
        for z in dist[1:]:
            f.predict()
            f.update(float(z), H_IMPELLER, f.settings.impeller_noise_m2)
            v_imp.append(float(f.x[1]))
        ok = idx >= settle
        out["boat_velocity_rms_error_impeller_only_m_s"] = _rms((np.array(v_imp) - v_true[idx])[ok])
        # accelerometer only: integrate from the true speed at the settling time (its best case)
        start = int(np.argmax(ok))
        v_acc = v_true[idx[start]] + np.concatenate([[0.0], np.cumsum(acc[start + 1:]) * dt])
        d_acc = np.concatenate([[0.0], np.cumsum(v_acc[1:]) * dt])
        out["boat_velocity_rms_error_accel_only_m_s"] = _rms(v_acc - v_true[idx[start:]])
        span_acc = d_true[idx[-1]] - d_true[idx[start]]
        out["boat_distance_error_accel_only_pct"] = float(100 * (d_acc[-1] - span_acc) / span_acc)
    try:
        motion = load_samples(shore_dir, "motion")
    except FileNotFoundError:
        out["motion_samples"] = 0
        return out
    out["motion_samples"] = len(motion)
    if not motion:
        return out
    lag = int(motion[-1]["values"].get("lag_samples", 0))
    idx, v = _series(motion, "velocity", lag)
    ok = (idx >= settle) & (idx < len(v_true))
    out["boat_velocity_rms_error_m_s"] = _rms(v[ok] - v_true[idx[ok]])
    if "boat_water_speed_m_s" in truth:  # what an impeller and an accelerometer can observe: no current
        water = np.asarray(truth["boat_water_speed_m_s"])
        out["boat_velocity_through_water_rms_error_m_s"] = _rms(v[ok] - water[idx[ok]])
    idx, d = _series(motion, "distance_water", lag)
    span = d_true[idx[-1]] - d_true[idx[0]]
    out["boat_distance_m"] = float(span)
    out["boat_distance_error_pct"] = float(100 * ((d[-1] - d[0]) - span) / span)
    idx, c = _series(motion, "com_velocity", lag)
    if len(idx):
        ok = (idx >= settle) & (idx < len(v_true))
        com = np.asarray(truth["com_velocity_m_s"])
        out["com_velocity_rms_error_m_s"] = _rms(c[ok] - com[idx[ok]])
    smoothed = _smoothed_velocity(shore_dir, manifest)
    if smoothed is not None:
        ok = np.arange(len(smoothed)) >= round(SMOOTHED_SETTLE_S * fs)
        ok &= np.isfinite(smoothed)
        n = min(len(smoothed), len(v_true))
        out["boat_velocity_rms_error_smoothed_m_s"] = _rms((smoothed[:n] - v_true[:n])[ok[:n]])
    statuses = [int(r["values"].get("status", 0)) for r in motion]
    from gateway.fusion import FLAGS

    out["motion_flags"] = {name: sum(1 for s in statuses if s & (1 << b)) for b, name in FLAGS.items()
                           if any(s & (1 << b) for s in statuses)}
    return out
