"""The held-out evaluation (``orac evaluate``, src/orac/cli/evaluate.py; ``orac bench budget``): the demo's
estimation over many seeds and rates, offline, against truth.

Each run simulates the crew (``sim``, the field given), configures every node from what a user has only
(``setup.json`` and ``calibration/``, as the demo does), runs the nodes' numpy reference estimators
(``src/orac/instruments/<kind>/reference.py``) and the gateway's own boat-motion fusion on the stimulus
(:func:`offline_shore`), stores the outputs as shore does, and judges them with each instrument's evaluation
(:func:`evaluate_run`). :func:`run` runs many and summarises each key as ``<key>_mean`` and ``<key>_worst``.
"""

from __future__ import annotations

import json
import re
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from orac.gateway.assembler import NodeSample, Record
from orac.gateway.config import parse
from orac.gateway.fusion import GpsSource, processor_for
from orac.gateway.gps import ListSource, parse_lines
from orac.instruments import INSTRUMENTS, node_configs, oarangle, strokes
from orac.instruments.boat import GPS_STREAM
from orac.instruments.boat import reference as boat_node
from orac.instruments.oarlock import reference as force_oarlock
from orac.instruments.oarlock.calibrate import BRIDGE_LSB_V
from orac.instruments.seat import reference as kd
from orac.instruments.stretcher import reference as force_stretcher
from orac.instruments.stretcher.calibrate import PLATE_LSB_V
from orac.protocol.generated import BY_KIND
from orac.sim import field as fx
from orac.sim import gps as simgps
from orac.sim import scenario
from orac.sim.output import read_manifest, read_setup, read_stimulus

DEFAULT_SEEDS = tuple(range(3001, 3009))
DEFAULT_RATES = (20.0, 23.0, 26.0, 29.0, 32.0, 35.0, 38.0, 40.0)
TUNING_SEEDS = "1-999"  # every seed the estimators' settings and the tests' bounds were chosen on
HEADLINE = (
    "pin_force_rms_error_pct_fs", "stretcher_force_rms_error_pct_fs", "stretcher_cof_rms_error_mm",
    "seat_velocity_rms_error_m_s", "seat_accel_rms_error_m_s2", "sweep_rms_error_deg", "tilt_rms_error_deg",
    "feather_rms_error_deg", "boat_velocity_rms_error_m_s", "boat_velocity_rms_error_impeller_only_m_s",
    "boat_velocity_rms_error_accel_only_m_s", "boat_velocity_rms_error_accel_only_true_start_m_s",
    "boat_velocity_through_water_rms_error_m_s", "boat_distance_error_pct",
    "boat_velocity_rms_error_with_gps_m_s", "boat_velocity_rms_error_gps_only_m_s", "boat_distance_error_with_gps_pct",
    "stroke_work_error_pct_mean", "catch_factor_error_ms_rms",
)  # fmt: skip
# The "done when" bounds (worst case over held-out runs, typical field); None: reported only.
BOUNDS: dict[str, float] = {
    "pin_force_rms_error_pct_fs": 1.0, "stretcher_force_rms_error_pct_fs": 1.0, "stretcher_cof_rms_error_mm": 5.0,
    "seat_velocity_rms_error_m_s": 0.02, "seat_accel_rms_error_m_s2": 0.3, "sweep_rms_error_deg": 0.75,
    "tilt_rms_error_deg": 0.75, "feather_rms_error_deg": 2.0, "boat_velocity_rms_error_m_s": 0.03,
    "boat_distance_error_pct": 0.5, "stroke_work_error_pct_mean": 2.0,
}  # fmt: skip
# A crew's figures beside the single's (orac demo's keys): per seat and per oar, and the crew's synchrony.
CREW_HEADLINE = ("crew_catch_timing_error_ms_rms", "crew_force_onset_error_ms_rms", "crew_catch_offset_true_ms_rms")
CREW_BOUNDS = {"crew_catch_timing_error_ms_rms": 2.0, "crew_force_onset_error_ms_rms": 3.0}  # issue 14, an eight
PER_SEAT = re.compile(r"^(seat|oar)\d+_.*(error|offset).*$")
IDEAL_ATTITUDE_BOUNDS = {"sweep_rms_error_deg": 0.5, "tilt_rms_error_deg": 0.5, "feather_rms_error_deg": 1.5}


def _rows(values: dict[str, np.ndarray], n: int) -> list[dict[str, Any]]:
    keys = list(values)
    return [{"seq": k + 1, "sync_counter": (k % 240) + 1, "t": k * 0.01, "valid": True,
             "values": {key: float(values[key][k]) for key in keys}} for k in range(n)]  # fmt: skip


def _write(shore: Path, node: str, rows: list[dict[str, Any]]) -> None:
    with (shore / f"{node}.jsonl").open("w") as fh:
        for r in rows:
            fh.write(json.dumps(r) + "\n")


def _default(kind: str, key: str) -> float:
    return float(next(p.default for p in BY_KIND[kind].parameters if p.key == key))


def offline_shore(user_dir: Path, shore: Path) -> None:
    """Every node's output from its numpy reference on the stimulus, configured from what the user has only,
    and the gateway's motion stream from them, stored as shore stores them (``<node>.jsonl``)."""
    setup = read_setup(user_dir)
    nodes = node_configs(user_dir, setup)
    fs = float(setup["sample_rate_hz"])
    dt = 1.0 / fs
    n = int(setup["n_samples"])
    shore.mkdir(parents=True, exist_ok=True)
    outputs: dict[str, dict[str, np.ndarray]] = {}
    for node in nodes:
        kind, inst, prm = node["kind"], node["instance"], node["parameters"]
        stim = read_stimulus(user_dir / "stimulus" / f"{kind}-{inst}.csv")
        name = f"{kind}{inst}"
        if kind == "seat":
            scale = float(prm["encoder_scale"])
            counts = np.asarray(stim["encoder_counts"], dtype=np.int64)
            offsets = kd.latch_offsets(np.asarray(stim["sync_latch_us"], dtype=np.int64), dt) \
                if "sync_latch_us" in stim else None  # the node's latched SYNC times (DESIGN section 3)
            est = kd.run_lagged((counts + 0.5) * scale, _default("seat", "natural_frequency"),
                                _default("seat", "damping_ratio"), _default("seat", "process_noise_q"),
                                float(prm["measurement_noise_r"]), dt, offsets)  # fmt: skip
            outputs[name] = {"status": np.zeros(n), "position": est[:, 0], "velocity": est[:, 1],
                             "acceleration": est[:, 2], "encoder_counts": counts.astype(float)}  # fmt: skip
        elif kind == "oarlock":
            volts = force_oarlock.antialias(np.asarray(stim["bridge_code"], dtype=float) * BRIDGE_LSB_V, fs,
                                            _default("oarlock", "anti_alias_cutoff"))  # fmt: skip
            f = force_oarlock.force(volts, float(prm["c0"]), float(prm["c1"]), float(prm["c2"]))
            outputs[name] = {"status": np.where(np.isfinite(f), 0.0, 1.0), "pin_force": np.nan_to_num(f)}
            if "sweep_code" in stim:  # the gate's sweep potentiometer, as the node scales it (oarlock_channel.c);
                # shore times each catch from it (src/orac/instruments/strokes.py), so the crew's synchrony does
                sweep = ((np.asarray(stim["sweep_code"], dtype=float) - float(prm.get("sweep_zero_code", _default(
                    "oarlock", "sweep_zero_code")))) * float(prm.get("sweep_lsb", _default("oarlock", "sweep_lsb")))
                    + float(prm.get("sweep_offset", _default("oarlock", "sweep_offset"))))  # fmt: skip
                outputs[name]["sweep_angle"] = np.round(sweep / 0.01) * 0.01  # the PDO's INTEGER16 of 0.01 deg
        elif kind == "stretcher":
            cutoff = _default("stretcher", "anti_alias_cutoff")  # each channel's anti-alias filter, as the node
            v = np.column_stack([force_oarlock.antialias(np.asarray(stim[f"ch{j}"], dtype=float) * PLATE_LSB_V, fs,
                                                         cutoff) for j in range(1, 7)])  # fmt: skip
            mats = {s: np.array([[float(prm[f"{s}_{c}_ch{j}"]) for c in ("cf", "cx", "cy", "cs")]
                                 for j in range(1, 7)]) for s in ("push", "pull")}  # fmt: skip
            offsets = np.array([float(prm[f"offset_ch{j}"]) for j in range(1, 7)])
            e = force_stretcher.estimate(mats["push"], mats["pull"], v, offsets, float(prm["cof_force_threshold"]))
            outputs[name] = {"status": np.where(e["cof_valid"], 0.0, 4.0), "normal_force": e["normal"],
                             "centre_of_force_x": e["x"], "centre_of_force_y": e["y"], "shear_force": e["shear"]}
        elif kind == "oarangle":
            est = oarangle.offline_angles(user_dir, inst, prm)
            outputs[name] = {"status": np.zeros(n), "sweep": est[:, 0], "tilt": est[:, 1], "feather": est[:, 2]}
        elif kind == "boat":
            acc = np.column_stack([stim[f"acc_{a}"] for a in "xyz"]).astype(np.int64)
            bo = boat_node.run(acc, np.asarray(stim["impeller_pulses"], dtype=np.int64),
                                float(prm["impeller_constant"]), dt=dt,
                                tilt_time_constant_s=float(prm["tilt_time_constant"]),
                                mounting_tilt_rad=float(prm["mounting_tilt"]))  # fmt: skip
            status = np.where(bo.accel_fault, 2.0, 0.0) + np.where(bo.impeller_stopped, 4.0, 0.0)
            outputs[name] = {"status": status, "surge_acceleration": bo.surge_acceleration_m_s2,
                             "distance": bo.distance_m, "impeller_pulses": np.asarray(stim["impeller_pulses"],
                                                                                       dtype=float)}  # fmt: skip
        else:
            continue
        _write(shore, name, _rows(outputs[name], n))
    config = parse({"boat": "evaluate", "sample_rate_hz": fs, "recording_dir": str(shore / "unused"),
                    "nodes": nodes})  # fmt: skip
    if processor_for(config) is None:
        return
    # the boat node and every seat (a crew's centre of mass: src/orac/gateway/fusion.py), as the gateway assembles them
    streams = [s for s in ("boat1", *sorted((k for k in outputs if k.startswith("seat")), key=lambda k: int(k[4:])))
               if s in outputs]
    log = user_dir / simgps.LOG_PATH
    # the boat as configured (impeller + accelerometer), and, when the session has a receiver's log, the same
    # boat with its GPS receiver feeding the fusion (the stream ``motion_gps``)
    runs: list[tuple[str, GpsSource | None]] = [("motion", None)]
    if log.exists():
        fixes, _parser = parse_lines(log.read_text(encoding="ascii").splitlines())
        runs.append((GPS_STREAM, ListSource(fixes)))
    for stream, source in runs:
        proc = processor_for(config, gps=source)
        assert proc is not None
        motion: list[dict[str, Any]] = []
        for k in range(n):
            samples: dict[str, NodeSample] = {s: NodeSample(s, {key: float(v[k]) for key, v in outputs[s].items()})
                                              for s in streams}  # fmt: skip
            # the record's time is UTC (the gateway's TIME object), as the receiver's fixes are
            out = proc.process(Record(k + 1, (k % 240) + 1, simgps.SESSION_EPOCH_S + k * dt, samples))
            if out is not None:
                motion.append({"seq": k + 1, "t": k * dt, "valid": True, "values": out})
        _write(shore, stream, motion)


def evaluate_run(seed: int, rate: float, fld: fx.Field, seconds: float = 30.0,
                 keep: Path | None = None, gps: bool = True, boat_type: str = "1x") -> dict[str, Any]:
    """One held-out run: simulate, configure from the user's side, estimate offline, judge as the demo does.

    ``boat_type`` (src/orac/protocol/crew.py): the crew simulated; every node of it estimated offline, judged with the
    demo's crew keys.

    With ``gps`` the session also has the boat's GPS log and the fusion runs a second time with the receiver
    (``*_with_gps`` figures); the figures without it are the boat as the demo configures it."""
    with tempfile.TemporaryDirectory(prefix="orac-evaluate-") as tmp:
        root = keep if keep is not None else Path(tmp)
        sim_dir, shore = root / "sim", root / "shore"
        scenario.write_session(sim_dir, scenario.simulate("steady", boat_type, seconds, rate, 100.0, seed,
                                                              field=fld))
        if gps:  # the boat's GPS receiver (a speed coach carries one): its NMEA log on the user's side
            simgps.write_session_log(sim_dir, seed)
        offline_shore(sim_dir, shore)
        manifest = read_manifest(sim_dir)
        result: dict[str, Any] = {"seed": seed, "rate_spm": rate, "boat_type": boat_type}
        for kind in sorted({n.kind for n in manifest.nodes if n.kind in INSTRUMENTS and n.kind != "hr"}):
            result.update(INSTRUMENTS[kind].evaluate(shore, sim_dir, manifest, **(
                {"offline": False} if kind == "oarangle" else {})))
        result.update(strokes.evaluate(shore, sim_dir, manifest))
    result.update(best_single_input(result))
    return result


# The single inputs each configuration is judged against: every one is what a user computes from that one
# sensor (src/orac/instruments/boat: the accelerometer's one integration constant comes from the impeller's
# distance over the settling time, which no figure judges).
SINGLES = {
    "": ("boat_velocity_rms_error_impeller_only_m_s", "boat_velocity_rms_error_accel_only_m_s"),
    "_with_gps": ("boat_velocity_rms_error_impeller_only_m_s", "boat_velocity_rms_error_accel_only_m_s",
                  "boat_velocity_rms_error_gps_only_m_s"),
}  # fmt: skip


def best_single_input(result: dict[str, Any]) -> dict[str, Any]:
    """For the fusion without and with GPS: the best single input's figure, and whether the fusion is worse."""
    out: dict[str, Any] = {}
    for suffix, keys in SINGLES.items():
        fused = result.get(f"boat_velocity_rms_error{suffix}_m_s")
        singles = [float(result[k]) for k in keys if result.get(k) is not None and np.isfinite(float(result[k]))]
        if fused is None or not singles:
            continue
        out[f"boat_velocity_best_single_input{suffix}_m_s"] = min(singles)
        out[f"boat_velocity_worse_than_best_single_input{suffix}"] = bool(float(fused) > min(singles))
    return out


def summarise(runs: list[dict[str, Any]], keys: Sequence[str] = HEADLINE) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key in keys:
        vals = np.array([float(r[key]) for r in runs if r.get(key) is not None and np.isfinite(float(r[key]))])
        if not vals.size:
            continue
        out[f"{key}_mean"] = round(float(vals.mean()), 5)
        out[f"{key}_worst"] = round(float(vals[np.argmax(np.abs(vals))]), 5)
    for suffix in SINGLES:
        judged = [r for r in runs if f"boat_velocity_worse_than_best_single_input{suffix}" in r]
        if judged:
            out[f"boat_velocity_runs_worse_than_best_single_input{suffix}"] = sum(
                1 for r in judged if r[f"boat_velocity_worse_than_best_single_input{suffix}"])
    return out


def crew_keys(runs: list[dict[str, Any]]) -> list[str]:
    """A crew's keys to summarise beside HEADLINE: the synchrony, then every seat's and oar's error figures
    (``seat3_sweep_rms_error_deg``, ``oar5_pin_force_rms_error_pct_fs``, ``oar2_catch_offset_true_ms_mean``, ...),
    ordered by seat or oar number."""
    found = {k for r in runs for k, v in r.items() if PER_SEAT.match(k) and isinstance(v, (int, float))
             and not isinstance(v, bool)}  # fmt: skip

    def order(key: str) -> tuple[str, int, str]:
        m = re.match(r"^(seat|oar)(\d+)_(.*)$", key)
        assert m is not None
        return m.group(1), int(m.group(2)), m.group(3)

    return [*CREW_HEADLINE, *sorted(found, key=order)]


def run(seeds: Sequence[int], rates: Sequence[float], fld: fx.Field, grid: bool = False, seconds: float = 30.0,
        progress: Callable[[str], None] | None = None, gps: bool = True, boat_type: str = "1x") -> dict[str, Any]:
    pairs = [(s, r) for s in seeds for r in rates] if grid else [
        (s, rates[i % len(rates)]) for i, s in enumerate(seeds)]
    runs = []
    for seed, rate in pairs:
        started = time.monotonic()
        runs.append(evaluate_run(seed, rate, fld, seconds, gps=gps, boat_type=boat_type))
        if progress is not None:
            r = runs[-1]
            sync = (f", catch timing {r.get('crew_catch_timing_error_ms_rms', float('nan')):.2f} ms RMS"
                    if boat_type != "1x" else "")  # fmt: skip
            progress(f"seed {seed} at {rate:g} spm: sweep {r.get('sweep_rms_error_deg', float('nan')):.2f} "
                     f"deg, boat velocity {r.get('boat_velocity_rms_error_m_s', float('nan')):.3f} m/s{sync} "
                     f"({time.monotonic() - started:.1f} s)")
    summary = summarise(runs)
    if boat_type != "1x":
        summary.update(summarise(runs, crew_keys(runs)))
    bounds = IDEAL_ATTITUDE_BOUNDS if fld.ideal else BOUNDS
    if boat_type != "1x":
        bounds = {**bounds, **CREW_BOUNDS}
    failing = {k: summary[f"{k}_worst"] for k, b in bounds.items() if f"{k}_worst" in summary
               and abs(summary[f"{k}_worst"]) > b}  # fmt: skip
    return {"field": fld.describe(), "seeds": list(seeds), "rates_spm": list(rates), "grid": grid,
            "seconds": seconds, "gps": gps, "runs": runs, **summary, "bounds": bounds, "over_bound": failing,
            "tuning_seeds": TUNING_SEEDS, "boat_type": boat_type}  # fmt: skip
