"""The heart-rate node's stimulus: one pulse per R wave from the chest-strap receiver, as a beat count and the
last beat's age at each SYNC (simulator code, loaded by :mod:`orac.sim.stimulus` from this path; it imports only
the simulator)."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

from orac.sim import sensors as sn
from orac.sim.stimulus import World

KIND = "hr"
SCALINGS = {"beat_count": "cumulative beats since the node started",
            "last_beat_age_us": "us from the last beat to this SYNC, -1 before the first"}  # fmt: skip
TRUTH = {"heart_rate": "hr{n}_bpm", "beats_accepted": "hr{n}_beat_count"}


def setup(suite: sn.SensorSuite) -> dict[str, Any]:
    return {}


def stimulate(w: World, s: int) -> None:
    t, fld, suite, col, programme = w.t, w.fld, w.suite, w.col, w.programme
    r = w.crew.rowers[s - 1]
    frac = np.array([programme.hr_fraction(float(x)) for x in t])
    bpm_target = r.resting_hr_bpm + frac * (r.max_hr_bpm - r.resting_hr_bpm)
    beats = sn.heart_beats(t[0] - 2.0, t[-1] + 1.0, bpm_target, t, w.stroke_hz, suite.heart, w.rng(f"hr-{s}"))
    count, age = sn.heart_stimulus(beats, t)
    if fld.on("clock_drift"):  # the node times the beat's age with its own crystal
        ppm = fld.amount("clock_drift") * float(w.frng(f"clock_drift-hr-{s}").uniform(-1, 1))
        age = np.where(age >= 0, np.round(age * (1 + 1e-6 * ppm)), age).astype(np.int64)
    idx = np.clip(np.searchsorted(beats, t, side="right"), 1, beats.size - 1)
    col(f"hr{s}_bpm", 60.0 / (beats[idx] - beats[idx - 1]), "1/min", "instantaneous heart rate (R-R containing t)")
    col(f"hr{s}_beat_count", count, "beats", "beats since the first sample")
    w.stimulus(KIND, s, {"beat_count": (count, "beats"), "last_beat_age_us": (age, "us")},
               "one pulse per R wave from the chest-strap receiver")  # fmt: skip
    w.instances[f"hr-{s}"] = {"beats_s": beats.round(6).tolist(), **asdict(suite.heart)}
