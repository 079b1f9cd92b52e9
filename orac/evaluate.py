"""Judge a session against the simulator's truth.

Sample ``seq`` (1-based SYNC sequence number) belongs to truth row
``seq - 1``. Every figure here is computed from what shore stored, so the
whole chain (node estimate, PDO scaling, gateway alignment, Zenoh) is in it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from shore.subscriber import load_samples
from sim.output import read_truth

# Seconds skipped at the start of a session before errors are counted: the
# Kalman differentiator starts from v = a = 0 and needs a few time constants.
SETTLE_S = 2.0


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def seat_errors(shore_dir: Path, truth_path: Path, node: str = "seat1") -> dict[str, Any]:
    truth, _units, manifest = read_truth(truth_path)
    rows = [r for r in load_samples(shore_dir, node) if r.get("valid")]
    seq = np.array([int(r["seq"]) for r in rows], dtype=np.int64)
    if len(seq) == 0:
        return {"seat_samples_valid": 0}
    idx = seq - 1
    prefix = node.rstrip("0123456789")
    inst = node[len(prefix):]
    base = f"seat{inst}"
    scale = float(manifest.parameters.get("encoder_scale_m", 1e-4))
    counts = np.array([r["values"]["encoder_counts"] for r in rows])
    pos = np.array([r["values"]["position"] for r in rows])
    vel = np.array([r["values"]["velocity"] for r in rows])
    acc = np.array([r["values"]["acceleration"] for r in rows])
    settled = idx >= round(SETTLE_S * manifest.sample_rate_hz)
    true_counts = truth[f"{base}_position_m"][idx] / scale
    return {
        "seat_samples_valid": len(seq),
        "seat_encoder_max_error_counts": float(np.max(np.abs(counts - true_counts))),
        "seat_position_rms_error_m": _rms((pos - truth[f"{base}_position_m"][idx])[settled]),
        "seat_velocity_rms_error_m_s": _rms((vel - truth[f"{base}_velocity_m_s"][idx])[settled]),
        "seat_accel_rms_error_m_s2": _rms((acc - truth[f"{base}_accel_m_s2"][idx])[settled]),
    }
