"""Per-stroke power in the demo: what shore computes from the nodes' pin force and oar angle
(shore/strokes.py) against the simulator's truth (DESIGN §10: within ±2 % of simulated truth).

Truth per stroke is the handle power the simulator integrates over the drive (catch to finish of the
truth's sweep): the work the rower puts into the oar. Measured is the moment arm (from the boat's rig in
the manifest) times the integral of the oarlock node's pin force over the oar attitude node's sweep. The
catch factor (seat node) and the peak foot force (stretcher node) of the same strokes are compared likewise.
Strokes are matched by their catch time (within 0.1 s); the first SETTLE_S are the attitude filter's start.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from orac.instruments.oarangle import SETTLE_S  # the attitude filter's start transient
from shore import strokes as st
from shore.store import has_samples
from shore.subscriber import load_samples
from sim.output import Manifest, read_truth

MATCH_S = 0.1


def _series(shore_dir: Path, node: str, key: str, n: int) -> np.ndarray:
    out = np.full(n, np.nan)
    for r in load_samples(shore_dir, node):
        seq = int(r["seq"]) - 1
        if 0 <= seq < n and r.get("valid") and key in r["values"]:
            out[seq] = float(r["values"][key])
    return out


def _arm(sim_dir: Path) -> float:
    """The moment arm from the rig as the user measured it (setup.json), not the simulator's own."""
    from sim.output import read_setup

    rig = read_setup(sim_dir)["rig"]
    keys = ("oar_length_m", "inboard_m", "hand_from_end_m", "blade_centre_from_tip_m")  # handle_moment_arm_m's
    return st.handle_moment_arm_m(**{k: float(rig[k]) for k in keys if k in rig})


def evaluate(shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]:
    n, fs = manifest.n_samples, float(manifest.sample_rate_hz)
    truth, _u, _ = read_truth(sim_dir / "truth.parquet")
    t = np.arange(n) / fs
    arm = _arm(sim_dir)
    errors: list[float] = []
    catch_factor: list[float] = []
    foot: list[float] = []
    out: dict[str, Any] = {}
    seat = _series(shore_dir, "seat1", "velocity", n) if has_samples(shore_dir, "seat1") else None
    plate = _series(shore_dir, "stretcher1", "normal_force", n) if has_samples(shore_dir, "stretcher1") else None
    oars = sorted(int(node.instance) for node in manifest.nodes if node.kind == "oarangle")
    for o in oars:
        if not has_samples(shore_dir, f"oarangle{o}") or not has_samples(shore_dir, f"oarlock{o}"):
            continue
        measured = st.strokes(t, _series(shore_dir, f"oarangle{o}", "sweep", n),
                              _series(shore_dir, f"oarlock{o}", "pin_force", n), moment_arm_m=arm,
                              seat_velocity_m_s=seat, foot_force_n=plate)  # fmt: skip
        true_sweep = np.asarray(truth[f"oar{o}_sweep_deg"][:n], dtype=float)
        power = np.asarray(truth[f"oar{o}_handle_power_w"][:n], dtype=float)
        reference = st.strokes(t, true_sweep, np.asarray(truth[f"oarlock{o}_pin_force_n"][:n], dtype=float),
                               moment_arm_m=arm, seat_velocity_m_s=np.asarray(truth["seat1_velocity_m_s"][:n]),
                               foot_force_n=np.asarray(truth["stretcher1_normal_force_n"][:n]))  # fmt: skip
        for s in measured:
            if not s.complete or s.t_catch_s < SETTLE_S:
                continue
            ref = [r for r in reference if r.complete and abs(r.t_catch_s - s.t_catch_s) < MATCH_S]
            if not ref:
                continue
            i0, i1 = ref[0].i_catch, ref[0].i_finish
            true_work = float(np.trapezoid(power[i0 : i1 + 1], dx=1.0 / fs))
            errors.append(100.0 * (s.work_j - true_work) / true_work)
            if seat is not None:
                catch_factor.append(s.catch_factor_ms - ref[0].catch_factor_ms)
            if plate is not None:
                foot.append(100.0 * (s.peak_foot_force_n - ref[0].peak_foot_force_n) / ref[0].peak_foot_force_n)
        out[f"oar{o}_strokes"] = sum(1 for s in measured if s.complete)
    if errors:
        e = np.array(errors)
        out["stroke_work_error_pct_mean"] = round(float(e.mean()), 3)
        out["stroke_work_error_pct_worst"] = round(float(e[np.argmax(np.abs(e))]), 3)
        out["stroke_work_strokes_judged"] = len(errors)
    # catch factor (seat node velocity vs oar attitude node sweep) and peak foot force, against the same
    # metrics of the truth (the simulated rower's catch factor is about +50 ms: its seat turns after the handle)
    cf = np.array([x for x in catch_factor if np.isfinite(x)])
    if cf.size:
        out["catch_factor_error_ms_rms"] = round(float(np.sqrt(np.mean(cf**2))), 2)
    ff = np.array([x for x in foot if np.isfinite(x)])
    if ff.size:
        out["peak_foot_force_error_pct_worst"] = round(float(ff[np.argmax(np.abs(ff))]), 3)
    return out
