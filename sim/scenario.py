"""Scenarios: named simulated sessions, written as truth + stimulus.

This first scenario is kinematic: the seat follows a smooth stroke cycle at a
given rate, and the encoder quantises it. The physical model of crew, boat
and oars replaces it scenario by scenario.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sim.output import Column, Manifest, NodeStimulus, write_manifest, write_stimulus, write_truth

SEAT_NODE_ID = 0x20
DEFAULT_ENCODER_SCALE_M = 1e-4  # metres per count, as configured in the seat node


@dataclass(frozen=True)
class SeatCycle:
    """Seat travel through one stroke: forward stop at the catch, back at the finish."""

    rate_spm: float = 34.0
    drive_fraction: float = 0.40  # of the cycle (drive:recovery about 1:1.5 at race pace)
    travel_m: float = 0.62
    front_stop_m: float = 0.10  # seat position at the catch, from the encoder's zero

    def kinematics(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration of the seat relative to the boat."""
        period = 60.0 / self.rate_spm
        phase = np.mod(t, period) / period
        fd = self.drive_fraction
        drive = phase < fd
        u = np.where(drive, phase / fd, (phase - fd) / (1.0 - fd))
        dur = np.where(drive, fd * period, (1.0 - fd) * period)
        half = self.travel_m / 2.0
        sign = np.where(drive, 1.0, -1.0)
        pos = self.front_stop_m + np.where(drive, half * (1 - np.cos(np.pi * u)), half * (1 + np.cos(np.pi * u)))
        vel = sign * half * np.pi / dur * np.sin(np.pi * u)
        acc = sign * half * (np.pi / dur) ** 2 * np.cos(np.pi * u)
        return pos, vel, acc


def generate(
    out_dir: Path,
    seconds: float = 30.0,
    rate_spm: float = 34.0,
    sample_rate_hz: float = 100.0,
    seed: int = 1,
    encoder_scale_m: float = DEFAULT_ENCODER_SCALE_M,
) -> Manifest:
    """Write a single-scull seat session to ``out_dir`` and return its manifest."""
    if seconds <= 0:
        raise ValueError("seconds must be positive")
    n = round(seconds * sample_rate_hz)
    t = np.arange(n) / sample_rate_hz
    cycle = SeatCycle(rate_spm=rate_spm)
    pos, vel, acc = cycle.kinematics(t)
    counts = np.floor(pos / encoder_scale_m).astype(np.int64)  # quantisation of an ideal encoder
    out_dir.mkdir(parents=True, exist_ok=True)
    manifest = Manifest(
        scenario="single-steady",
        seed=seed,
        sample_rate_hz=sample_rate_hz,
        n_samples=n,
        parameters={"rate_spm": rate_spm, "seconds": seconds, "encoder_scale_m": encoder_scale_m},
        nodes=[NodeStimulus("seat", 1, SEAT_NODE_ID, "stimulus/seat-1.csv")],
    )
    write_stimulus(
        out_dir / "stimulus" / "seat-1.csv",
        "seat",
        {"encoder_counts": (counts, "counts")},
        comment=f"encoder scale {encoder_scale_m} m/count",
    )
    write_truth(
        out_dir / "truth.parquet",
        {
            "t_s": Column(t, "s", "nominal sample time (sample index / sample rate)"),
            "seat1_position_m": Column(pos, "m", "seat position relative to the boat, from the encoder zero"),
            "seat1_velocity_m_s": Column(vel, "m/s", "seat velocity relative to the boat"),
            "seat1_accel_m_s2": Column(acc, "m/s^2", "seat acceleration relative to the boat"),
            "seat1_encoder_counts": Column(counts, "counts", "encoder reading (what the node sees)"),
        },
        manifest,
    )
    write_manifest(out_dir, manifest)
    return manifest
