"""The heart-rate node in the demo: R-R intervals and rate against the simulator's beats."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from shore.subscriber import load_samples
from sim.output import Manifest

KIND = "hr"


def node_parameters(user_dir: Path, setup: dict[str, Any], instance: int) -> dict[str, float | int]:
    return {"sample_period": round(1e6 / float(setup["sample_rate_hz"]))}


def evaluate(shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]:
    """Each accepted beat's interval against the true one (the simulator's beat times)."""
    rows = [r for r in load_samples(shore_dir, "hr1") if r.get("valid")]
    out: dict[str, Any] = {"hr_samples_valid": len(rows)}
    beats = np.array(manifest.parameters["instances"]["hr-1"]["beats_s"])
    dt = 1.0 / manifest.sample_rate_hz
    from protocol.generated import HR

    new_beat = 1 << next(b for b, n in HR.flags["hr_status"].items() if n == "new_beat")
    rejected = 1 << next(b for b, n in HR.flags["hr_status"].items() if n == "interval_rejected")
    errors = []
    for r in rows:
        if int(r["values"].get("status", 0)) & new_beat:
            t = (int(r["seq"]) - 1) * dt
            j = int(np.searchsorted(beats, t, side="right")) - 1
            if j >= 1:
                errors.append(float(r["values"]["beat_interval"]) - (beats[j] - beats[j - 1]))
    out["hr_beats_accepted"] = len(errors)
    out["hr_beats_rejected"] = sum(1 for r in rows if int(r["values"].get("status", 0)) & rejected)
    if errors:
        e = np.abs(np.array(errors))
        out["hr_interval_max_error_ms"] = float(1e3 * e.max())
        out["hr_rate_bpm"] = float(rows[-1]["values"].get("heart_rate", 0.0))
    return out
