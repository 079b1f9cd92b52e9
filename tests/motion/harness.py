"""Simulated sessions turned into gateway records without a bus (for the fusion tests).

The nodes' outputs come from the numpy references of their estimators
(src/orac/instruments/<kind>/reference.py), quantised to their PDO scaling as the wire does; the C
nodes are checked against the same references end to end on vcan0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from orac.gateway.assembler import NodeSample, Record
from orac.gateway.config import GatewayConfig, NodeConfig
from orac.instruments.boat import reference as boat_node
from orac.instruments.seat import reference as kd
from orac.sim.scenario import Session, simulate

EPOCH_S = 1_780_000_000.0  # UTC of the session's first SYNC (any fixed instant)
SEAT_OMEGA, SEAT_ZETA, SEAT_Q = 4.0, 1e-4, 1e6


@dataclass
class Prepared:
    session: Session
    truth: dict[str, np.ndarray]
    records: list[Record]
    boat: boat_node.BoatNodeOutput
    impeller_m_per_pulse: float
    dt: float


def truth_of(session: Session) -> dict[str, np.ndarray]:
    return {k: np.asarray(c.values) for k, c in session.truth.items()}


def calibrated_impeller_constant(seed: int = 99, seconds: float = 120.0) -> float:
    """c of eq. 5.33 as a crew would fit it: row a measured course in still water, c = metres / pulses."""
    s = simulate("single-steady", "1x", seconds, 30.0, 100.0, seed, 1e-4, calibration=False)
    t = truth_of(s)
    pulses = s.stimulus["stimulus/boat-1.csv"][1]["impeller_pulses"][0]
    return float(t["boat_distance_m"][-1] / pulses[-1])


def rest_recording_from_manifest(instance: dict[str, Any], seconds: float = 10.0, rate_hz: float = 100.0,
                                 seed: int = 0) -> np.ndarray:
    """Codes the simulated boat accelerometer (its drawn axes, gains, offsets, mount) reads at rest, level: built
    from the truth, which only a test isolating the fusion may do (a session's own rest record is
    ``calibration/boat-1-rest.csv``)."""
    from orac.sim import sensors as sn

    acc = instance["accelerometer"]
    triad = sn.Triad(np.array(acc["axes_in_enclosure"]), np.array(acc["gains"]), np.array(acc["offsets"]),
                     np.array(acc["enclosure_in_mount"]), float(acc["noise"]), float(acc["lsb"]), 16)
    n = round(seconds * rate_hz)
    return triad.read(np.tile(np.array([0.0, 0.0, sn.G]), (n, 1)), np.random.default_rng(seed))


def prepare(seconds: float = 60.0, rate: float = 34.0, seed: int = 3, current_m_s: float = 0.0,
            impeller_m_per_pulse: float | None = None, encoder_scale_m: float = 1e-4,
            mutate: Any = None, seat_accelerometer: bool = False) -> Prepared:
    s = simulate("single-steady", "1x", seconds, rate, 100.0, seed, encoder_scale_m, calibration=False,
                 current_m_s=current_m_s)
    t = truth_of(s)
    dt = 1.0 / s.manifest.sample_rate_hz
    c = calibrated_impeller_constant() if impeller_m_per_pulse is None else impeller_m_per_pulse
    cols = s.stimulus["stimulus/boat-1.csv"][1]
    acc = np.column_stack([cols[f"acc_{a}"][0] for a in "xyz"]).astype(np.int64)
    pulses = np.asarray(cols["impeller_pulses"][0], dtype=np.int64)
    counts = np.asarray(s.stimulus["stimulus/seat-1.csv"][1]["encoder_counts"][0], dtype=np.int64)
    if mutate is not None:
        acc, pulses, counts = mutate(acc, pulses, counts)
    from orac.instruments.boat.calibrate import rest_tilt

    tilt = rest_tilt(rest_recording_from_manifest(s.manifest.parameters["instances"]["boat-1"]))
    boat = boat_node.run(acc, pulses, c, dt=dt, tilt_time_constant_s=0.0, mounting_tilt_rad=tilt)
    z = (counts + 0.5) * encoder_scale_m
    seat = kd.run_lagged(z, SEAT_OMEGA, SEAT_ZETA, SEAT_Q, encoder_scale_m**2 / 12, dt)
    jumps = np.zeros(len(z), dtype=bool)
    jumps[1:] = np.abs(np.diff(counts)) * encoder_scale_m > 5.0 * dt
    seat_abs = None
    if seat_accelerometer:  # a hypothetical seat accelerometer: bias 0.1 m/s^2, noise 0.03 m/s^2 (as the boat's)
        noise = np.random.default_rng(seed + 100).normal(0.0, 0.03, len(z))
        seat_abs = t["boat_accel_m_s2"] + t["seat1_accel_m_s2"] + 0.1 + noise
    records: list[Record] = []
    for k in range(len(pulses)):
        bstatus = (2 if boat.accel_fault[k] else 0) | (4 if boat.impeller_stopped[k] else 0)
        bvalues = {"status": float(bstatus),
                   "surge_acceleration": round(boat.surge_acceleration_m_s2[k], 3),
                   "distance": round(boat.distance_m[k], 3), "impeller_pulses": float(pulses[k])}
        svalues = {"status": 2.0 if jumps[k] else 0.0, "position": round(seat[k, 0], 4),
                   "velocity": round(seat[k, 1], 4), "acceleration": round(seat[k, 2], 3),
                   "encoder_counts": float(counts[k])}
        if seat_abs is not None:
            svalues["absolute_acceleration"] = round(float(seat_abs[k]), 3)
        records.append(Record(k + 1, (k % 240) + 1, EPOCH_S + k * dt,
                              {"boat1": NodeSample("boat1", bvalues), "seat1": NodeSample("seat1", svalues)}))
    return Prepared(s, t, records, boat, c, dt)


def config(motion: dict[str, Any] | None = None, seats: bool = True) -> GatewayConfig:
    nodes = [NodeConfig("boat", 1, 0x10)]
    if seats:
        nodes.append(NodeConfig("seat", 1, 0x20, parameters={"smoother_lag": 1}))
    cfg = GatewayConfig("test", 100.0, __import__("pathlib").Path("/tmp"), nodes=tuple(nodes))
    if motion is not None:
        object.__setattr__(cfg, "motion", motion)
    return cfg


def rms(x: np.ndarray) -> float:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else float("nan")


def stream(outputs: list[dict[str, float] | None], key: str, lag: int) -> tuple[np.ndarray, np.ndarray]:
    """(truth index, values) of one field of the motion stream; row k describes SYNC k - lag."""
    idx = [k - lag for k, o in enumerate(outputs) if o is not None and key in o]
    val = [o[key] for o in outputs if o is not None and key in o]
    return np.array(idx, dtype=np.int64), np.array(val, dtype=float)
