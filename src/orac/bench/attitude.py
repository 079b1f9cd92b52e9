"""``orac bench attitude``: Monte-Carlo accuracy of the attitude estimator after thesis 4.7, and its cost.

Random rotations, stratified into rotation-angle bins (uniform angle within
each bin, uniform random axis), two vector pairs observed with isotropic
white noise in both frames: the Earth's field at Christchurch (57 uT, dip
-68.5 deg, so 21.5 deg from gravity) with the magnetometer's noise (0.05 uT
per axis) and gravity with the accelerometer's (0.02 m/s^2 per axis). Per bin
it prints the RMS rotation error of ORAC's estimator (the C build,
``orac-attitude-tool --fresh``: TRIAD reference then two reference-relative
OLAE steps, the node's path after a reset), the Wahba optimum (Davenport's
q-method, numpy), TRIAD, the thesis's plain eq. 4.50 without a reference,
and the Cramer-Rao bound for the same noise; and, under callgrind, the
instructions per update of the C estimator beside a C q-method (Jacobi).
The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import itertools
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from orac.instruments import oarangle as inst
from orac.instruments.oarangle import reference as ref
from orac.instruments.oarangle.reference import cayley, quaternion_to_rotation
from orac.repo import HOST_BIN

TOOL = HOST_BIN / "orac-attitude-tool"
FIELD_UT, DIP_DEG, G = 57.0, -68.5, 9.80665
MAG_NOISE, ACC_NOISE = 0.05, 0.02
BINS_DEG = (0, 30, 60, 90, 120, 150, 170, 180)


def _rotations(rng: np.random.Generator, lo_deg: float, hi_deg: float, n: int) -> np.ndarray:
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = np.radians(rng.uniform(lo_deg, hi_deg, n))
    q = np.column_stack([np.cos(angle / 2), axis * np.sin(angle / 2)[:, None]])
    return np.array([quaternion_to_rotation(x) for x in q])


def observations(rng: np.random.Generator, a: np.ndarray) -> np.ndarray:
    """(n, 12): loom mag, loom acc, rigger mag, rigger acc, noisy, for R = A r."""
    dip = np.radians(DIP_DEG)
    b = FIELD_UT * np.array([np.cos(dip), 0.0, -np.sin(dip)])
    g = np.array([0.0, 0.0, G])
    n = a.shape[0]
    rig_b = b + rng.normal(0, MAG_NOISE, (n, 3))
    rig_g = g + rng.normal(0, ACC_NOISE, (n, 3))
    loom_b = np.einsum("nji,j->ni", a, b) + rng.normal(0, MAG_NOISE, (n, 3))
    loom_g = np.einsum("nji,j->ni", a, g) + rng.normal(0, ACC_NOISE, (n, 3))
    return np.hstack([loom_b, loom_g, rig_b, rig_g])


def _run_tool(obs: np.ndarray, weight: float, extra: list[str]) -> np.ndarray:
    text = "\n".join(" ".join(f"{v:.9g}" for v in row) for row in obs) + "\n"
    out = subprocess.run(
        [str(TOOL), "--fresh", "--base-weight", f"{weight:.9g}", *extra],
        input=text,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    res = np.array([[float(x) for x in ln.split()] for ln in out.splitlines()])
    rot: np.ndarray = res[:, :9].reshape(-1, 3, 3)
    return rot


def _angle_error(est: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Rotation angle of est truth' from its skew part and trace (accurate near 0 and 180 deg)."""
    d = est @ np.transpose(truth, (0, 2, 1))
    s = np.stack([d[:, 2, 1] - d[:, 1, 2], d[:, 0, 2] - d[:, 2, 0], d[:, 1, 0] - d[:, 0, 1]], 1)
    out: np.ndarray = np.arctan2(np.linalg.norm(s, axis=1) / 2, (np.trace(d, axis1=1, axis2=2) - 1) / 2)
    return out


def _rms_deg(x: np.ndarray) -> float:
    return float(np.degrees(np.sqrt(np.mean(np.square(x)))))


def accuracy(per_bin: int, seed: int) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    sig = np.array([MAG_NOISE / FIELD_UT, ACC_NOISE / G])
    weight = float((sig[0] / sig[1]) ** 2)
    w = np.array([1.0, weight])
    dip = np.radians(DIP_DEG)
    crb = ref.crb_rms(np.array([[np.cos(dip), 0.0, -np.sin(dip)], [0.0, 0.0, 1.0]]), sig)
    bins: dict[str, Any] = {}
    for lo, hi in itertools.pairwise(BINS_DEG):
        a = _rotations(rng, lo, hi, per_bin)
        obs = observations(rng, a)
        unit = obs.reshape(-1, 4, 3)
        unit = unit / np.linalg.norm(unit, axis=2, keepdims=True)
        orac = _run_tool(obs, weight, [])
        wahba = np.array([ref.davenport(u[[2, 3]], u[[0, 1]], w) for u in unit])
        triad = np.array([ref.triad(u[[2, 3]], u[[0, 1]]) for u in unit])
        plain = np.array([ref.cayley(ref.olae(u[[2, 3]], u[[0, 1]], w)) for u in unit])
        row = {
            "orac_rms_deg": _rms_deg(_angle_error(orac, a)), "wahba_rms_deg": _rms_deg(_angle_error(wahba, a)),
            "triad_rms_deg": _rms_deg(_angle_error(triad, a)), "olae_plain_rms_deg": _rms_deg(_angle_error(plain, a)),
            "crb_rms_deg": float(np.degrees(crb)), "rotations": per_bin,
        }  # fmt: skip
        row["orac_over_crb"] = row["orac_rms_deg"] / row["crb_rms_deg"]
        bins[f"{lo}-{hi}"] = {k: round(v, 5) if isinstance(v, float) else v for k, v in row.items()}
    return bins


def instructions(samples: int, seed: int) -> dict[str, Any]:
    """Instructions per update under callgrind (host -O2 build): ORAC's att_update vs a C q-method."""
    if shutil.which("valgrind") is None:
        return {"callgrind": "valgrind not installed"}
    rng = np.random.default_rng(seed)
    obs = observations(rng, _rotations(rng, 0, 180, samples))
    text = "\n".join(" ".join(f"{v:.9g}" for v in row) for row in obs) + "\n"
    # the recursive filter needs a sequence an oar could make: a sweep of +-50 deg at 0.55 Hz, 100 Hz samples
    sweep = np.radians(50.0) * np.sin(2 * np.pi * 0.55 * np.arange(samples) / 100.0)
    smooth = observations(rng, np.array([cayley(np.array([0.0, 0.0, np.tan(x / 2)])) for x in sweep]))
    smooth_text = "\n".join(" ".join(f"{v:.9g}" for v in row) for row in smooth) + "\n"
    spec = ",".join(str(x) for x in (*inst.FILTER_JERK_DENSITY, inst.FILTER_MAG_NOISE_UT,
                                     inst.FILTER_ACC_NOISE_M_S2, 0.0, 0.25, 0.03, 0.01, 0.005, 0.0, 0.005))  # fmt: skip
    out: dict[str, Any] = {}
    for label, extra, function in (
        ("orac", ["--fresh"], "att_update"),
        ("orac_tracking", [], "att_update"),
        ("orac_filter", ["--filter", spec], "att_filter_update"),
        ("qmethod", ["--qmethod"], "qmethod"),
    ):
        data = smooth_text if label == "orac_filter" else text
        with tempfile.TemporaryDirectory() as tmp:
            cg = Path(tmp) / "cg.out"
            subprocess.run(
                ["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", str(TOOL), *extra],
                input=data,
                capture_output=True,
                text=True,
                check=True,
            )
            ann = subprocess.run(
                ["callgrind_annotate", "--inclusive=yes", str(cg)], capture_output=True, text=True, check=True
            ).stdout
        total = None
        for line in ann.splitlines():
            m = re.match(r"\s*([\d,]+)\s+\(.*?\)\s+.*?:(\w+)\b", line) or re.match(r"\s*([\d,]+)\s+.*?:(\w+)\b", line)
            if m and m.group(2) == function:
                total = int(m.group(1).replace(",", ""))
                break
        out[f"{label}_instructions_per_update"] = round(total / samples, 1) if total else None
    if out.get("orac_instructions_per_update") and out.get("qmethod_instructions_per_update"):
        out["orac_over_qmethod"] = round(
            out["orac_instructions_per_update"] / out["qmethod_instructions_per_update"], 3
        )
    if out.get("orac_filter_instructions_per_update") and out.get("qmethod_instructions_per_update"):
        out["orac_filter_over_qmethod"] = round(
            out["orac_filter_instructions_per_update"] / out["qmethod_instructions_per_update"], 3
        )
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="orac bench attitude", description=__doc__.split("\n\n")[0])
    p.add_argument("--per-bin", type=int, default=3000, help="random rotations per angle bin (default 3000)")
    p.add_argument("--seed", type=int, default=6)
    p.add_argument("--callgrind-samples", type=int, default=2000)
    p.add_argument("--json", action="store_true", help="(the JSON line is always printed last)")
    args = p.parse_args(argv)
    if not TOOL.exists():
        print(f"bench attitude: {TOOL} is not built (cmake --build build/host)", file=sys.stderr)
        return 1
    bins = accuracy(args.per_bin, args.seed)
    print(
        f"Monte-Carlo, {args.per_bin} rotations per bin, field {FIELD_UT} uT at dip {DIP_DEG} deg, noise "
        f"{MAG_NOISE} uT / {ACC_NOISE} m/s^2 per axis; RMS rotation error, deg"
    )
    print(f"{'bin deg':>9} {'ORAC':>8} {'Wahba':>8} {'TRIAD':>8} {'4.50 plain':>10} {'CRB':>8} {'ORAC/CRB':>9}")
    for name, row in bins.items():
        print(
            f"{name:>9} {row['orac_rms_deg']:8.4f} {row['wahba_rms_deg']:8.4f} {row['triad_rms_deg']:8.4f} "
            f"{row['olae_plain_rms_deg']:10.4f} {row['crb_rms_deg']:8.4f} {row['orac_over_crb']:9.3f}"
        )
    cost = instructions(args.callgrind_samples, args.seed)
    print("instructions per update (callgrind, host -O2):", ", ".join(f"{k} {v}" for k, v in cost.items()))
    print(json.dumps({"bins": bins, **cost}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
