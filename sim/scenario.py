"""Scenarios: named simulated sessions, written as truth + stimulus + calibration data.

A scenario is a crew programme (rate, pressure and stroke length through
time) run through the physical model of :mod:`sim.model`, with the 3-D oar
motion, boat pitch and heave added, and every instrument read through its
sensor model (:mod:`sim.sensors`).

Node ids (one node per instrument instance, DESIGN §2):

==========  ===================  ===========================
kind        instance             node id
==========  ===================  ===========================
boat        1                    0x10
seat        seat s (bow = 1)     0x20 + s - 1
oarlock     oar o                0x30 + o - 1
oarangle    oar o                0x40 + o - 1
stretcher   seat s               0x50 + s - 1
hr          seat s               0x60 + s - 1
==========  ===================  ===========================

Truth columns are named ``boat_*``, ``seat{s}_*``, ``rower{s}_*``,
``stretcher{s}_*``, ``hr{s}_*``, ``oar{o}_*`` and ``oarlock{o}_*``; every
column's unit and meaning is in the Arrow field metadata. Oar numbering: see
:mod:`sim.boats`.
"""

from __future__ import annotations

import itertools
import math
import zlib
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from sim import sensors as sn
from sim.boats import BOAT_TYPES, BOATS, G_M_S2, WATER_DENSITY_KG_M3, Crew, make_crew, oar_layout
from sim.model import Programme, RowingModel, Trajectory, plan_strokes, smoothstep
from sim.output import Column, Manifest, NodeStimulus, write_manifest, write_stimulus, write_truth

SEAT_NODE_ID = 0x20
BOAT_NODE_ID = 0x10
OARLOCK_NODE_BASE = 0x30
OARANGLE_NODE_BASE = 0x40
STRETCHER_NODE_BASE = 0x50
HR_NODE_BASE = 0x60
# metres per count: a 0.05 mm magnetic strip/encoder, the resolution the seat's acceleration
# estimate needs to reach 0.3 m/s² RMS (orac bench seat: 0.37 m/s² at 0.1 mm, 0.22 at 0.05 mm)
DEFAULT_ENCODER_SCALE_M = 5e-5

# Waterline length and beam (m) for the hydrostatic pitch stiffness.
_WATERLINE = {"1x": (7.6, 0.29), "2x": (9.5, 0.36), "2-": (9.5, 0.36), "4x": (12.0, 0.47), "4-": (12.0, 0.47),
              "8+": (16.8, 0.56)}  # fmt: skip
_HEAVE_FRACTION = 0.25  # of the inertial limit: buoyancy restores most of the vertical exchange


def race_pressure_for_rate(rate_spm: float) -> float:
    """Pressure (fraction of race pressure) a crew rows at a given steady rate."""
    return float(np.clip(0.55 + 0.45 * (rate_spm - 18.0) / 16.0, 0.45, 1.12))


def _hr_fraction_for_rate(rate_spm: float) -> float:
    return float(np.clip(0.50 + 0.42 * (rate_spm - 18.0) / 16.0, 0.45, 0.97))


@dataclass(frozen=True)
class ScenarioSpec:
    name: str
    description: str
    default_rate_spm: float
    default_seconds: float
    rate_range: tuple[float, float]
    warmup_s: float
    build: Callable[[float, float, float | None], Programme]  # (rate, seconds, pressure) -> programme


def _steady(rate: float, seconds: float, pressure: float | None) -> Programme:
    press = race_pressure_for_rate(rate) if pressure is None else pressure
    frac = _hr_fraction_for_rate(rate)
    return Programme(rate_spm=lambda t: rate, pressure=lambda t: press, hr_fraction=lambda t: frac)


def _light(rate: float, seconds: float, pressure: float | None) -> Programme:
    press = 0.40 if pressure is None else pressure
    return Programme(rate_spm=lambda t: rate, pressure=lambda t: press, hr_fraction=lambda t: 0.45)


def _race_start(rate: float, seconds: float, pressure: float | None) -> Programme:
    press = 1.08 if pressure is None else pressure
    lengths = (0.5, 0.75, 0.75, 0.9)  # half slide, three-quarter, three-quarter, nearly full, then full

    def rate_at(t: float) -> float:
        return rate + 8.0 * math.exp(-max(t, 0.0) / 8.0)

    return Programme(
        rate_spm=rate_at,
        pressure=lambda t: press * (1.0 + 0.08 * math.exp(-max(t, 0.0) / 10.0)),
        stroke_length=lambda k: lengths[k] if k < len(lengths) else 1.0,
        start_from_rest=True,
        hr_fraction=lambda t: 0.97 - 0.37 * math.exp(-max(t, 0.0) / 25.0),
    )


def _ladder(rate: float, seconds: float, pressure: float | None) -> Programme:
    rates = np.arange(20.0, rate + 0.1, 4.0) if rate >= 20.0 else np.array([rate])
    step = seconds / rates.size

    def rate_at(t: float) -> float:
        return float(rates[min(int(max(t, 0.0) // step), rates.size - 1)])

    return Programme(
        rate_spm=rate_at,
        pressure=lambda t: race_pressure_for_rate(rate_at(t)) if pressure is None else pressure,
        hr_fraction=lambda t: _hr_fraction_for_rate(rate_at(t)),
    )


SCENARIOS: dict[str, ScenarioSpec] = {
    s.name: s
    for s in (
        ScenarioSpec(
            "steady",
            "steady state at a given rate (18-40 spm), pressure rising with rate",
            34.0,
            30.0,
            (18.0, 40.0),
            12.0,
            _steady,
        ),
        ScenarioSpec(
            "race-start",
            "standing start: short strokes at a high rate settling to race pace",
            38.0,
            30.0,
            (30.0, 44.0),
            0.0,
            _race_start,
        ),
        ScenarioSpec(
            "light-paddling", "light paddling at low rate and pressure", 20.0, 30.0, (14.0, 26.0), 15.0, _light
        ),
        ScenarioSpec(
            "rate-ladder",
            "rate steps of 4 spm from 20 spm up to the given rate",
            36.0,
            60.0,
            (20.0, 40.0),
            12.0,
            _ladder,
        ),
    )
}
SCENARIOS["single-steady"] = ScenarioSpec(
    "single-steady", "the default: an elite men's single sculler at steady race pace", 34.0, 30.0, (18.0, 40.0), 12.0,
    _steady,
)  # fmt: skip


def _rng(seed: int, name: str) -> np.random.Generator:
    """An independent, reproducible stream per named use, whatever the order of use."""
    return np.random.default_rng(np.random.SeedSequence(entropy=seed, spawn_key=(zlib.crc32(name.encode()),)))


# -- 3-D oar motion, boat pitch and heave ------------------------------------------------

_ENTRY_LEAD_S, _ENTRY_S = 0.08, 0.12  # blade goes in from 80 ms before the catch, over 120 ms
_EXIT_LEAD_S, _EXIT_S = 0.04, 0.14
_FEATHER_DELAY_S, _FEATHER_S = 0.02, 0.20  # feathering just after the release
_SQUARE_LEAD_S, _SQUARE_S = 0.32, 0.24  # squaring ends 80 ms before the catch


def _window(t: np.ndarray, start: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    s, ds, dds = smoothstep((t - start) / width)
    return s, ds / width, dds / width**2


def blade_attitude(
    t: np.ndarray, catches: list[float], finishes: list[float], tilt_in: float, tilt_out: float
) -> dict[str, np.ndarray]:
    """Tilt (blade in at the catch, out at the release, above the water on the recovery) and
    feather (squared before the catch, feathered after the release), with their rates."""
    c = np.array([*catches, np.inf])
    f = np.array([*finishes, np.inf])
    # Immersion: the stroke whose entry has begun most recently.
    k = np.clip(np.searchsorted(c - _ENTRY_LEAD_S, t, side="right") - 1, 0, None)
    ci = c[k]
    fi = f[np.minimum(np.searchsorted(f, ci, side="left"), f.size - 1)]
    e, de, _dde = _window(t, ci - _ENTRY_LEAD_S, _ENTRY_S)
    x, dx, _ddx = _window(t, fi - _EXIT_LEAD_S, _EXIT_S)
    before = t < c[0] - _ENTRY_LEAD_S
    imm = np.where(before, 0.0, e * (1 - x))
    dimm = np.where(before, 0.0, de * (1 - x) - e * dx)
    tilt = tilt_out + (tilt_in - tilt_out) * imm
    tilt_rate = (tilt_in - tilt_out) * dimm
    # Feather: the recovery following the most recent finish.
    j = np.searchsorted(f, t, side="right") - 1
    has = j >= 0
    fj = f[np.maximum(j, 0)]
    cn = c[np.searchsorted(c, np.where(has, fj, -np.inf), side="right")] if c.size else np.full_like(t, np.inf)
    a, da, _ = _window(t, fj + _FEATHER_DELAY_S, _FEATHER_S)
    q, dq, _ = _window(t, cn - _SQUARE_LEAD_S, _SQUARE_S)
    feathered = np.where(has, a * (1 - q), np.where(t < c[0] - _SQUARE_LEAD_S, 1.0, 0.0))
    dfeathered = np.where(has, da * (1 - q) - a * dq, 0.0)
    if not finishes:  # waiting at the catch before the first stroke
        first = _window(t, np.full_like(t, c[0] - _SQUARE_LEAD_S), _SQUARE_S)
        feathered = np.where(t < c[0], 1 - first[0], 0.0)
        dfeathered = np.where(t < c[0], -first[1], 0.0)
    return {
        "tilt": tilt, "tilt_rate": tilt_rate, "feather": np.radians(90.0) * feathered,
        "feather_rate": np.radians(90.0) * dfeathered,
    }  # fmt: skip


def _rot_z(a: np.ndarray) -> np.ndarray:
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _rot_x(a: np.ndarray) -> np.ndarray:
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _rot_y(a: np.ndarray) -> np.ndarray:
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def oar_rotation(side: int, sweep: np.ndarray, tilt: np.ndarray, feather: np.ndarray) -> np.ndarray:
    """Oar frame in the rigger frame, (N, 3, 3): Rz(s sweep) Rx(tilt) Ry(s feather)."""
    out: np.ndarray = _rot_z(side * sweep) @ _rot_x(tilt) @ _rot_y(side * feather)
    return out


def oar_angular_velocity(
    side: int,
    sweep: np.ndarray,
    sweep_rate: np.ndarray,
    tilt: np.ndarray,
    tilt_rate: np.ndarray,
    feather_rate: np.ndarray,
) -> np.ndarray:
    """Angular velocity of the oar in the rigger frame, (N, 3)."""
    psi = side * sweep
    ez = np.stack([np.zeros_like(psi), np.zeros_like(psi), np.ones_like(psi)], -1)
    ex1 = np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], -1)
    ey2 = np.stack([-np.sin(psi) * np.cos(tilt), np.cos(psi) * np.cos(tilt), np.sin(tilt)], -1)
    out: np.ndarray = (
        (side * sweep_rate)[:, None] * ez + tilt_rate[:, None] * ex1 + (side * feather_rate)[:, None] * ey2
    )
    return out


# -- the session --------------------------------------------------------------------------


@dataclass
class Session:
    manifest: Manifest
    truth: dict[str, Column]
    stimulus: dict[str, tuple[str, dict[str, tuple[np.ndarray, str]], str]]  # file -> (kind, columns, comment)
    calibration: dict[str, tuple[dict[str, np.ndarray], str]]  # file -> (columns, comment)
    summary: dict[str, Any]


def simulate(
    scenario: str = "single-steady",
    boat: str = "1x",
    seconds: float | None = None,
    rate_spm: float | None = None,
    sample_rate_hz: float = 100.0,
    seed: int = 1,
    encoder_scale_m: float = DEFAULT_ENCODER_SCALE_M,
    pressure: float | None = None,
    current_m_s: float = 0.0,
    heading_deg: float = 45.0,
    substeps: int | None = None,
    suite: sn.SensorSuite | None = None,
    calibration: bool = True,
    progress: Callable[[float], None] | None = None,
    second_accelerometer_m: tuple[float, float, float] | None = None,
) -> Session:
    """Run a scenario in memory (see :func:`generate` to write it). ``second_accelerometer_m``: give each oar
    attitude node a second loom accelerometer there (oar frame, from the pin; eq. 4.87)."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; choose one of {', '.join(sorted(SCENARIOS))}")
    spec = SCENARIOS[scenario]
    if boat not in BOATS:
        raise ValueError(f"unknown boat type {boat!r}; choose one of {', '.join(BOAT_TYPES)}")
    seconds = spec.default_seconds if seconds is None else seconds
    rate = spec.default_rate_spm if rate_spm is None else rate_spm
    if not seconds > 0:
        raise ValueError("seconds must be positive")
    if not sample_rate_hz > 0:
        raise ValueError("sample rate must be positive")
    lo, hi = spec.rate_range
    if not lo <= rate <= hi:
        raise ValueError(f"rate {rate:g} spm is outside {lo:g}-{hi:g} spm for scenario {scenario!r}")
    if pressure is not None and not 0.1 <= pressure <= 1.3:
        raise ValueError("pressure must be between 0.1 and 1.3 (fraction of race pressure)")
    if not encoder_scale_m > 0:
        raise ValueError("encoder scale must be positive")
    if abs(current_m_s) > 2.0:
        raise ValueError("current must be within +-2 m/s")
    if substeps is None:
        substeps = max(1, math.ceil(200.0 / sample_rate_hz))  # integrate at >= 200 Hz
    suite = suite or sn.SensorSuite(encoder_scale_m=encoder_scale_m, heading_deg=heading_deg)
    if second_accelerometer_m is not None:
        x, y, z = (float(v) for v in second_accelerometer_m)
        suite = replace(suite, loom_second_accelerometer_m=(x, y, z))
    n = round(seconds * sample_rate_hz)
    if n < 2:
        raise ValueError("a session needs at least two samples")
    programme = spec.build(rate, seconds, pressure)
    crew = make_crew(boat, _rng(seed, "crew"))
    fs = sample_rate_hz
    warm = spec.warmup_s
    t_begin = -round(warm * fs) / fs
    plan = plan_strokes(crew, programme, t_begin, seconds, _rng(seed, "plan"))
    model = RowingModel(crew, current_m_s)
    v0 = 0.0 if programme.start_from_rest else None
    traj = model.run(plan, 0.0, n, fs, warmup_s=warm, substeps=substeps, v0=v0, progress=progress)
    t = np.arange(n) / fs
    truth, stim, cal, instances = _instrument(crew, model, traj, t, programme, suite, seed, calibration)
    summary = summarise(crew, model, traj, truth)
    summary.update({"scenario": scenario, "seconds": seconds, "seed": seed, "sample_rate_hz": fs})
    params: dict[str, Any] = {
        "rate_spm": rate, "seconds": seconds, "encoder_scale_m": suite.encoder_scale_m, "boat_type": boat,
        "pressure": pressure, "current_m_s": current_m_s, "substeps": substeps,
        "masses": {"hull_kg": crew.boat.hull_mass_kg, "cox_kg": crew.cox_mass_kg,
                   "rowers_kg": [r.mass_kg for r in crew.rowers]},
        "drag_k_n_s2_m2": crew.boat.drag_k, "rigging": asdict(crew.boat.rigging),
        "rigging_levers_m": {"hand": model.l_in, "blade": model.l_out}, "blade_k_n_s2_m2": model.k_blade,
        "crew": [asdict(r) for r in crew.rowers], "oars": [{"oar": o, "seat": s, "side": "port" if side > 0 else
                 "starboard"} for o, s, side in oar_layout(crew.boat)],
        "sensors": suite.to_dict(), "instances": instances, "scalings": SCALINGS,
        "node_id_scheme": {"boat": "0x10", "seat": "0x20+s-1", "oarlock": "0x30+o-1", "oarangle": "0x40+o-1",
                           "stretcher": "0x50+s-1", "hr": "0x60+s-1"},
        "calibration_files": sorted(cal), "summary": summary,
    }  # fmt: skip
    nodes = [NodeStimulus(kind, inst, node_id, path) for path, (kind, inst, node_id) in _node_entries(crew).items()]
    manifest = Manifest(scenario=scenario, seed=seed, sample_rate_hz=fs, n_samples=n, parameters=params, nodes=nodes)
    return Session(manifest, truth, stim, cal, summary)


def _node_entries(crew: Crew) -> dict[str, tuple[str, int, int]]:
    out = {"stimulus/boat-1.csv": ("boat", 1, BOAT_NODE_ID)}
    for s in range(1, crew.n + 1):
        out[f"stimulus/seat-{s}.csv"] = ("seat", s, SEAT_NODE_ID + s - 1)
        out[f"stimulus/stretcher-{s}.csv"] = ("stretcher", s, STRETCHER_NODE_BASE + s - 1)
        out[f"stimulus/hr-{s}.csv"] = ("hr", s, HR_NODE_BASE + s - 1)
    for o, _, _ in oar_layout(crew.boat):
        out[f"stimulus/oarlock-{o}.csv"] = ("oarlock", o, OARLOCK_NODE_BASE + o - 1)
        out[f"stimulus/oarangle-{o}.csv"] = ("oarangle", o, OARANGLE_NODE_BASE + o - 1)
    return out


SCALINGS: dict[str, dict[str, str]] = {
    "oarlock": {"bridge_code": f"int24, V = code * {sn.BRIDGE_LSB_V!r} V; V = C0 + C1 f + C2 f^2 (+ drift)",
                "sweep_code": f"uint16, sweep_deg = (code - 32768) * {sn.SWEEP_LSB_DEG!r} (+ offset), catch negative"},
    "oarangle": {"oar_mag_[xyz], rig_mag_[xyz]": f"int16, uT = code * {sn.MAG_LSB_UT!r}",
                 "oar_acc_[xyz], rig_acc_[xyz]": f"int16, m/s^2 = code * {sn.ACC_LSB!r} (specific force)"},
    "stretcher": {"ch1..ch6": f"int24, V = code * {sn.PLATE_LSB_V!r} V; Tables 3.1-3.3 in V/kgf, x,y in cm"},
    "seat": {"encoder_counts": "int32, position_m = counts * encoder_scale_m (floor)"},
    "boat": {"acc_[xyz]": f"int16, m/s^2 = code * {sn.ACC_LSB!r}, boat frame x bow, y port, z up",
             "impeller_pulses": "cumulative pulses, distance through water ~ pulses * metres_per_pulse"},
    "hr": {"beat_count": "cumulative beats since the node started",
           "last_beat_age_us": "us from the last beat to this SYNC, -1 before the first"},
}  # fmt: skip


def _instrument(
    crew: Crew,
    model: RowingModel,
    traj: Trajectory,
    t: np.ndarray,
    programme: Programme,
    suite: sn.SensorSuite,
    seed: int,
    calibration: bool,
) -> tuple[
    dict[str, Column],
    dict[str, tuple[str, dict[str, tuple[np.ndarray, str]], str]],
    dict[str, tuple[dict[str, np.ndarray], str]],
    dict[str, Any],
]:
    n = t.size
    fs = 1.0 / (t[1] - t[0])
    boat = crew.boat
    rig = boat.rigging
    cols: dict[str, Column] = {}
    stim: dict[str, tuple[str, dict[str, tuple[np.ndarray, str]], str]] = {}
    cal: dict[str, tuple[dict[str, np.ndarray], str]] = {}
    instances: dict[str, Any] = {}

    def col(name: str, values: np.ndarray, unit: str, description: str) -> None:
        cols[name] = Column(np.asarray(values), unit, description)

    v, a = traj.v_boat, traj.a_boat
    m_r = model.m_r
    # Boat pitch (quasi-static hydrostatic response to the crew's fore-aft mass shift) and heave.
    length, beam = _WATERLINE[boat.boat_type]
    k_pitch = WATER_DENSITY_KG_M3 * G_M_S2 * 0.6 * beam * length**3 / 12.0
    com_dev = traj.com - traj.com.mean(axis=1, keepdims=True)
    pitch = -G_M_S2 * np.sum(m_r[:, None] * com_dev, axis=0) / k_pitch
    heave = -_HEAVE_FRACTION * np.sum(m_r[:, None] * (traj.com_z - traj.com_z.mean(axis=1, keepdims=True)), 0)
    heave = heave / model.m_total
    heave_acc = np.gradient(np.gradient(heave, 1 / fs), 1 / fs)
    p_sys = model.m_hull * v + np.sum(m_r[:, None] * (v + traj.com_v), axis=0)

    col("t_s", t, "s", "nominal sample time (sample index / sample rate); row k belongs to SYNC k+1")
    col("boat_distance_m", traj.x_boat - traj.x_boat[0], "m", "distance over ground since the first sample")
    col("boat_velocity_m_s", v, "m/s", "hull velocity over ground, direction of travel positive")
    col("boat_accel_m_s2", a, "m/s^2", "hull acceleration in the direction of travel")
    col("boat_water_speed_m_s", v - traj.v_current, "m/s", "hull speed through the water (what the impeller sees)")
    col("boat_water_distance_m", traj.x_boat - traj.x_boat[0] - traj.v_current * t, "m", "distance through the water")
    col("boat_pitch_rad", pitch, "rad", "hull pitch, bow up positive")
    col("boat_heave_m", heave, "m", "hull heave, up positive")
    col("boat_heave_accel_m_s2", heave_acc, "m/s^2", "hull heave acceleration")
    col("drag_force_n", traj.drag, "N", "total drag D = k |v - v_c| (v - v_c)")
    col("propulsive_force_n", traj.propulsive_force, "N", "sum of blade forces in the direction of travel")
    col("system_momentum_kg_m_s", p_sys, "kg m/s", "momentum of boat (with cox) and rowers")
    col("com_velocity_m_s", p_sys / model.m_total, "m/s", "velocity of the system centre of mass (eq. 5.37)")
    col("com_accel_m_s2", (traj.propulsive_force - traj.drag) / model.m_total, "m/s^2",
        "acceleration of the system centre of mass (eq. 5.38)")  # fmt: skip

    # Boat-frame specific force and magnetic field.
    g = G_M_S2
    f_boat = np.column_stack(
        [
            a * np.cos(pitch) + (heave_acc + g) * np.sin(pitch),
            np.zeros(n),
            -a * np.sin(pitch) + (heave_acc + g) * np.cos(pitch),
        ]
    )
    b_world = sn.earth_field_world(suite)
    hd = np.radians(suite.heading_deg)
    cos_h, sin_h = np.cos(hd), np.sin(hd)
    b_h = np.array(  # Rz(h) b
        [cos_h * b_world[0] - sin_h * b_world[1], sin_h * b_world[0] + cos_h * b_world[1], b_world[2]]
    )
    b_boat = np.column_stack(
        [
            np.cos(pitch) * b_h[0] + np.sin(pitch) * b_h[2],
            np.full(n, b_h[1]),
            -np.sin(pitch) * b_h[0] + np.cos(pitch) * b_h[2],
        ]
    )
    boat_acc = sn.Triad.draw(suite.boat_acc, _rng(seed, "boat-1-draw"))
    noise = _rng(seed, "boat-1-noise")
    acc_codes = boat_acc.read(f_boat, noise)
    pulses = sn.impeller_pulses(cols["boat_water_distance_m"].values, suite.impeller, noise)
    instances["boat-1"] = {"accelerometer": boat_acc.describe(), "impeller": asdict(suite.impeller)}
    stim["stimulus/boat-1.csv"] = (
        "boat",
        {"acc_x": (acc_codes[:, 0], "code"), "acc_y": (acc_codes[:, 1], "code"), "acc_z": (acc_codes[:, 2], "code"),
         "impeller_pulses": (pulses, "pulses")},
        f"acc LSB {sn.ACC_LSB!r} m/s^2 (specific force, boat frame x bow y port z up); impeller nominal "
        f"{suite.impeller.metres_per_pulse} m/pulse",
    )  # fmt: skip

    {o: side for o, _, side in oar_layout(boat)}
    stroke_hz = float(np.mean([programme.rate_spm(float(x)) for x in t[:: max(1, n // 20)]])) / 60.0
    for s in range(1, crew.n + 1):
        i = s - 1
        col(f"seat{s}_position_m", traj.seat[i], "m", f"seat {s} position relative to the boat, from the encoder zero")
        col(f"seat{s}_velocity_m_s", traj.seat_v[i], "m/s", f"seat {s} velocity relative to the boat")
        col(f"seat{s}_accel_m_s2", traj.seat_a[i], "m/s^2", f"seat {s} acceleration relative to the boat")
        counts = sn.encoder_counts(traj.seat[i], suite.encoder_scale_m)
        col(f"seat{s}_encoder_counts", counts, "counts", "encoder reading (what the node sees)")
        stim[f"stimulus/seat-{s}.csv"] = ("seat", {"encoder_counts": (counts, "counts")},
                                          f"encoder scale {suite.encoder_scale_m} m/count")  # fmt: skip
        col(f"rower{s}_com_position_m", traj.com[i], "m", f"rower {s} body centre of mass relative to the boat")
        col(
            f"rower{s}_com_velocity_m_s",
            traj.com_v[i],
            "m/s",
            f"rower {s} centre of mass velocity relative to the boat",
        )
        col(f"rower{s}_com_accel_m_s2", traj.com_a[i], "m/s^2", f"rower {s} centre of mass acceleration rel. boat")
        col(f"rower{s}_com_rise_m", traj.com_z[i], "m", f"rower {s} vertical rise of the centre of mass")
        col(f"rower{s}_drive", traj.in_drive[i].astype(np.int8), "1", "1 while the blade is driving, else 0")
        f_hand_x = model.n_oars * traj.handle_force[i] * np.cos(traj.theta[i])
        f_foot = f_hand_x + m_r[i] * (traj.com_a[i] + a)  # eq. 1.6
        p_handle = model.n_oars * traj.handle_force[i] * model.l_in * traj.theta_rate[i]
        p_rower = p_handle + (f_foot - f_hand_x) * traj.com_v[i]
        col(f"rower{s}_power_w", p_rower, "W", "rower's mechanical power: handle power + (F_foot - F_hand,x) v_com")
        # Stretcher: normal force, shear and centre of force on the plate.
        q = np.clip((traj.com[i] - model.com_front[i]) / model.com_travel[i], 0, 1)
        shear = np.where(f_foot >= 0, f_foot * np.tan(np.radians(12.0 - 18.0 * q)), 0.15 * f_foot)
        cof_x = np.where(f_foot >= 0, 0.03 - 0.05 * q, 0.04)
        cof_y = 0.003 + 0.004 * np.sin(2 * np.pi * q)
        col(f"stretcher{s}_force_n", f_foot, "N", "stretcher force on the rower along the boat (eq. 1.6), push +")
        col(f"stretcher{s}_normal_force_n", f_foot, "N", "force normal to the foot plate (compression +)")
        col(f"stretcher{s}_shear_force_n", shear, "N", "shear along the plate, toward the toes +")
        col(f"stretcher{s}_cof_x_m", cof_x, "m", "centre of force along the plate from its centre, toward the toes +")
        col(f"stretcher{s}_cof_y_m", cof_y, "m", "centre of force across the plate, to the rower's left +")
        plate = sn.FootPlate.draw(suite.plate, _rng(seed, f"stretcher-{s}-draw"))
        pn = _rng(seed, f"stretcher-{s}-noise")
        codes = plate.read(f_foot / g, cof_x * 100, cof_y * 100, shear / g, pn)
        instances[f"stretcher-{s}"] = plate.describe()
        stim[f"stimulus/stretcher-{s}.csv"] = (
            "stretcher", {f"ch{j + 1}": (codes[:, j], "code") for j in range(6)},
            f"half-bridge channel voltages, LSB {sn.PLATE_LSB_V!r} V; coefficients in V/kgf with x,y in cm",
        )  # fmt: skip
        if calibration:
            grid = plate.calibration_grid(pn)
            cal[f"calibration/stretcher-{s}-grid.csv"] = (grid, "foot plate grid loading (thesis 3.6): loads in kgf, "
                                                          f"cm; channel codes LSB {sn.PLATE_LSB_V!r} V")  # fmt: skip
        # Heart.
        r = crew.rowers[i]
        frac = np.array([programme.hr_fraction(float(x)) for x in t])
        bpm_target = r.resting_hr_bpm + frac * (r.max_hr_bpm - r.resting_hr_bpm)
        beats = sn.heart_beats(t[0] - 2.0, t[-1] + 1.0, bpm_target, t, stroke_hz, suite.heart, _rng(seed, f"hr-{s}"))
        count, age = sn.heart_stimulus(beats, t)
        idx = np.clip(np.searchsorted(beats, t, side="right"), 1, beats.size - 1)
        col(f"hr{s}_bpm", 60.0 / (beats[idx] - beats[idx - 1]), "1/min", "instantaneous heart rate (R-R containing t)")
        col(f"hr{s}_beat_count", count, "beats", "beats since the first sample")
        stim[f"stimulus/hr-{s}.csv"] = ("hr", {"beat_count": (count, "beats"), "last_beat_age_us": (age, "us")},
                                        "one pulse per R wave from the chest-strap receiver")  # fmt: skip
        instances[f"hr-{s}"] = {"beats_s": beats.round(6).tolist(), **asdict(suite.heart)}

    r_u = np.array(suite.loom_cluster_m)
    lever_ratio = (rig.inboard_m + rig.oar_length_m - rig.inboard_m - 0.25) / rig.inboard_m
    for o, seat, side in oar_layout(boat):
        i = seat - 1
        att = blade_attitude(t, traj.catches[i], traj.finishes[i], math.radians(rig.tilt_drive_deg),
                             math.radians(rig.tilt_recovery_deg))  # fmt: skip
        sweep, sweep_rate, sweep_acc = traj.theta[i], traj.theta_rate[i], traj.theta_accel[i]
        omega = oar_angular_velocity(side, sweep, sweep_rate, att["tilt"], att["tilt_rate"], att["feather_rate"])
        omega_dot = np.gradient(omega, 1 / fs, axis=0)
        f_hand = traj.handle_force[i]
        f_blade = traj.blade_force[i]
        f_lock = f_hand + f_blade  # eq. 1.1
        col(f"oar{o}_sweep_rad", sweep, "rad", f"oar {o} horizontal angle from the perpendicular, catch negative")
        col(f"oar{o}_sweep_deg", np.degrees(sweep), "deg", f"oar {o} sweep angle")
        col(f"oar{o}_sweep_rate_rad_s", sweep_rate, "rad/s", f"oar {o} sweep angular velocity")
        col(f"oar{o}_sweep_accel_rad_s2", sweep_acc, "rad/s^2", f"oar {o} sweep angular acceleration")
        col(f"oar{o}_tilt_rad", att["tilt"], "rad", f"oar {o} loom angle to the horizontal, blade up +")
        col(f"oar{o}_tilt_deg", np.degrees(att["tilt"]), "deg", f"oar {o} tilt")
        col(f"oar{o}_feather_rad", att["feather"], "rad", f"oar {o} rotation about the loom, 0 square, pi/2 feathered")
        col(f"oar{o}_feather_deg", np.degrees(att["feather"]), "deg", f"oar {o} feather")
        for j, ax in enumerate("xyz"):
            col(f"oar{o}_omega_{ax}_rad_s", omega[:, j], "rad/s", f"oar {o} angular velocity, rigger frame {ax}")
            col(f"oar{o}_omega_dot_{ax}_rad_s2", omega_dot[:, j], "rad/s^2", f"oar {o} angular accel., rigger {ax}")
        col(f"oar{o}_handle_force_n", f_hand, "N", f"oar {o} handle force normal to the oar (eq. 1.3)")
        col(f"oar{o}_blade_force_n", f_blade, "N", f"oar {o} blade force normal to the oar (eq. 1.4)")
        col(f"oar{o}_blade_slip_m_s", traj.blade_slip[i], "m/s", f"oar {o} blade normal velocity through the water")
        col(f"oar{o}_blade_loss_power_w", f_blade * np.abs(traj.blade_slip[i]), "W", f"oar {o} power lost at the blade")
        col(
            f"oar{o}_handle_power_w",
            f_hand * model.l_in * sweep_rate,
            "W",
            f"oar {o} handle power relative to the boat",
        )
        col(f"oarlock{o}_pin_force_n", f_lock, "N", f"oarlock {o} force normal to the oar (eq. 1.1)")

        bridge = sn.Bridge.draw(suite.bridge, _rng(seed, f"oarlock-{o}-draw"))
        bn = _rng(seed, f"oarlock-{o}-noise")
        instances[f"oarlock-{o}"] = asdict(bridge)
        stim[f"stimulus/oarlock-{o}.csv"] = (
            "oarlock",
            {
                "bridge_code": (bridge.read(f_lock, t, bn), "code"),
                "sweep_code": (bridge.read_sweep(np.degrees(sweep), bn), "code"),
            },
            f"bridge LSB {sn.BRIDGE_LSB_V!r} V, V = C0 + C1 f + C2 f^2; sweep (code-32768)*{sn.SWEEP_LSB_DEG!r} deg",
        )  # fmt: skip
        if calibration:
            cal[f"calibration/oarlock-{o}-rig.csv"] = (bridge.calibration_rig(bn, lever_ratio),
                                                       f"hung-mass calibration (thesis 2.5), bridge LSB "
                                                       f"{sn.BRIDGE_LSB_V!r} V")  # fmt: skip

        # Attitude clusters: rigger cluster at the pin (boat motion only), loom cluster on the oar.
        sm = np.diag([float(side), float(side), 1.0])
        f_rig = f_boat @ sm
        b_rig = b_boat @ sm
        rot = oar_rotation(side, sweep, att["tilt"], att["feather"])
        r_rig = np.einsum("nij,j->ni", rot, r_u)
        a_rot = np.cross(omega_dot, r_rig) + np.cross(omega, np.cross(omega, r_rig))  # eq. 4.67-4.68
        f_oar = np.einsum("nji,nj->ni", rot, f_rig + a_rot)
        b_oar = np.einsum("nji,nj->ni", rot, b_rig)
        dn = _rng(seed, f"oarangle-{o}-draw")
        triads = {"oar_mag": sn.Triad.draw(suite.mag, dn), "oar_acc": sn.Triad.draw(suite.acc, dn),
                  "rig_mag": sn.Triad.draw(suite.mag, dn), "rig_acc": sn.Triad.draw(suite.acc, dn)}  # fmt: skip
        # A cluster's magnetometer and accelerometer share one enclosure, so one mounting rotation:
        # their misalignment relative to the enclosure is in their axes (which the 12-orientation
        # calibration of 4.10.2 measures), the enclosure's on the oar or rigger is common to both.
        for cluster in ("oar", "rig"):
            triads[f"{cluster}_acc"] = replace(triads[f"{cluster}_acc"], mount=triads[f"{cluster}_mag"].mount)
        an = _rng(seed, f"oarangle-{o}-noise")
        inputs = {"oar_mag": b_oar, "oar_acc": f_oar, "rig_mag": b_rig, "rig_acc": f_rig}
        readings = {name: triads[name].read(inputs[name], an) for name in triads}
        second: sn.Triad | None = None
        if suite.loom_second_accelerometer_m is not None:
            # eq. 4.86-4.87: a second accelerometer on a rigid extension of the loom cluster (its mount), with
            # errors of its own; its own random streams, so every other output is as without it
            r2 = np.array(suite.loom_second_accelerometer_m)
            r2_rig = np.einsum("nij,j->ni", rot, r2)
            a_rot2 = np.cross(omega_dot, r2_rig) + np.cross(omega, np.cross(omega, r2_rig))
            f_oar2 = np.einsum("nji,nj->ni", rot, f_rig + a_rot2)
            second = replace(sn.Triad.draw(suite.acc, _rng(seed, f"oarangle-{o}-acc2-draw")),
                             mount=triads["oar_mag"].mount)  # fmt: skip
            readings["oar_acc2"] = second.read(f_oar2, _rng(seed, f"oarangle-{o}-acc2-noise"))
        columns: dict[str, tuple[np.ndarray, str]] = {}
        for name, codes in readings.items():
            for j, ax in enumerate("xyz"):
                columns[f"{name}_{ax}"] = (codes[:, j], "code")
        for j, ax in enumerate("xyz"):
            col(
                f"oar{o}_loom_specific_force_{ax}_m_s2",
                f_oar[:, j],
                "m/s^2",
                "specific force at the loom cluster, oar frame",
            )
            col(f"oar{o}_loom_field_{ax}_ut", b_oar[:, j], "uT", "Earth field at the loom cluster, oar frame")
        stim[f"stimulus/oarangle-{o}.csv"] = (
            "oarangle", columns,
            f"mag LSB {sn.MAG_LSB_UT} uT, acc LSB {sn.ACC_LSB!r} m/s^2; oar_ = loom cluster, rig_ = rigger cluster; "
            f"side {'port' if side > 0 else 'starboard'}",
        )  # fmt: skip
        instances[f"oarangle-{o}"] = {name: tr.describe() for name, tr in triads.items()} | {
            "side": "port" if side > 0 else "starboard",
            "loom_cluster_m": list(suite.loom_cluster_m),
        }
        if second is not None:
            instances[f"oarangle-{o}"]["oar_acc2"] = second.describe()
            instances[f"oarangle-{o}"]["loom_second_accelerometer_m"] = list(suite.loom_second_accelerometer_m or ())
        if calibration:
            site = np.array([b_world[0], b_world[1], b_world[2]])  # table frame = world frame at the calibration site
            fields = {
                "oar_mag": site,
                "rig_mag": site,
                "oar_acc": np.array([0.0, 0.0, g]),
                "rig_acc": np.array([0.0, 0.0, g]),
            }
            data = sn.twelve_orientation_data(triads, fields, an)
            flat: dict[str, np.ndarray] = {k: data[k] for k in ("orientation", "placement", "turn", "sample")}
            for name in triads:
                for j, ax in enumerate("xyz"):
                    flat[f"{name}_{ax}"] = data[name][:, j]
            if second is not None:  # calibrated in a cube of its own: its own placement errors
                data2 = sn.twelve_orientation_data({"oar_acc2": second}, {"oar_acc2": fields["oar_acc"]},
                                                   _rng(seed, f"oarangle-{o}-acc2-cal"))  # fmt: skip
                for j, ax in enumerate("xyz"):
                    flat[f"oar_acc2_{ax}"] = data2["oar_acc2"][:, j]
            cal[f"calibration/oarangle-{o}-12orient.csv"] = (
                flat, "12-orientation calibration (thesis 4.10.2): placement 0 X_C=X_F, 1 X_C=Y_F Y_C=Z_F, 2 X_C=Z_F "
                "Y_C=X_F; turn 0 none, 1 180deg about Z_F, 2 about X_F, 3 about Y_F; table frame x north y west z up",
            )  # fmt: skip
            # In-boat mounting alignment (boat at rest, level): the oar held in known poses; its own stream,
            # so every other output is as before.
            mn = _rng(seed, f"oarangle-{o}-mount")
            poses_deg = sn.MOUNT_POSES
            poses = np.radians(np.array(poses_deg))
            rots = [oar_rotation(side, p[:1], p[1:2], p[2:3])[0] for p in poses]
            rest = {"mag": b_h @ sm, "acc": np.array([0.0, 0.0, g]) @ sm}
            mdata = sn.mount_alignment_data(triads, rots, rest, mn)
            mflat: dict[str, np.ndarray] = {"pose": mdata["pose"]}
            mflat["side"] = np.full(mdata["pose"].size, side, dtype=np.int64)
            for j, angle in enumerate(("sweep_deg", "tilt_deg", "feather_deg")):
                mflat[angle] = np.array(sn.MOUNT_POSES)[mdata["pose"] - 1, j]
            mflat["sample"] = mdata["sample"]
            for name in triads:
                for j, ax in enumerate("xyz"):
                    mflat[f"{name}_{ax}"] = mdata[name][:, j]
            cal[f"calibration/oarangle-{o}-mount.csv"] = (
                mflat, "in-boat mounting alignment: boat at rest, oar held still in each pose (sweep, tilt, "
                f"feather deg, rowing convention; side +1 port, -1 starboard) for {mdata['sample'].max() + 1} "
                f"samples; poses {'; '.join(f'{k + 1}: {a:g} {b:g} {c:g}' for k, (a, b, c) in enumerate(poses_deg))}",
            )  # fmt: skip
    return cols, stim, cal, instances


def summarise(crew: Crew, model: RowingModel, traj: Trajectory, truth: dict[str, Column]) -> dict[str, Any]:
    """The figures `orac sim --json` reports, measured on the truth."""
    t, v = traj.t, traj.v_boat
    stroke = crew.n - 1  # the stroke seat sets the rhythm
    catches = np.array([c for c in traj.catches[stroke] if t[0] <= c <= t[-1]])
    finishes = np.array(traj.finishes[stroke])
    rate = 60.0 / float(np.mean(np.diff(catches))) if catches.size >= 2 else float("nan")
    variation, catch_deg, finish_deg, drive_s = [], [], [], []
    th = np.degrees(traj.theta[stroke])
    for c0, c1 in itertools.pairwise(catches):
        w = (t >= c0) & (t < c1)
        variation.append((v[w].max() - v[w].min()) / v[w].mean() * 100)
        around = (t >= c0 - 0.3) & (t < c0 + 0.3)
        catch_deg.append(th[around].min())
        fin = finishes[(finishes > c0) & (finishes < c1)]
        if fin.size:
            drive_s.append(fin[0] - c0)
            near = (t >= fin[0] - 0.3) & (t < fin[0] + 0.3)
            finish_deg.append(th[near].max())
    span = slice(None)
    if catches.size >= 2:  # whole strokes only, for the balances
        span = slice(int(np.searchsorted(t, catches[0])), int(np.searchsorted(t, catches[-1])) + 1)
    ts = t[span]
    p_sys = truth["system_momentum_kg_m_s"].values[span]
    impulse = np.trapezoid(traj.propulsive_force[span] - traj.drag[span], ts)
    gross = np.trapezoid(np.abs(traj.propulsive_force[span]) + np.abs(traj.drag[span]), ts)
    momentum_err = abs((p_sys[-1] - p_sys[0]) - impulse) / gross * 100 if gross > 0 else 0.0
    duration = ts[-1] - ts[0]
    p_rower = sum(truth[f"rower{s}_power_w"].values[span] for s in range(1, crew.n + 1))
    p_drag = (traj.drag * v)[span]
    oars = [o for o in range(1, crew.n * model.n_oars + 1)]
    p_loss = sum(truth[f"oar{o}_blade_loss_power_w"].values[span] for o in oars)
    vc = traj.com_v[:, span]
    vb = v[span]
    ke = 0.5 * model.m_hull * vb**2 + np.sum(0.5 * model.m_r[:, None] * (vb + vc) ** 2, axis=0)
    mean_in = float(np.trapezoid(p_rower, ts) / duration)
    mean_out = float((np.trapezoid(p_drag, ts) + np.trapezoid(p_loss, ts)) / duration)
    power_err = abs(mean_in - mean_out - (ke[-1] - ke[0]) / duration) / mean_in * 100 if mean_in > 0 else 0.0
    mean_v = float(np.mean(v))
    return {
        "boat_type": crew.boat.boat_type,
        "rowers": crew.n,
        "stroke_rate_spm": round(rate, 3),
        "mean_boat_speed_m_s": round(mean_v, 4),
        "split_500m_s": round(500.0 / mean_v, 2) if mean_v > 0 else None,
        "boat_speed_variation_pct": round(float(np.mean(variation)), 2) if variation else None,
        "min_boat_speed_m_s": round(float(v.min()), 3),
        "max_boat_speed_m_s": round(float(v.max()), 3),
        "catch_angle_deg": round(float(np.mean(catch_deg)), 2) if catch_deg else None,
        "finish_angle_deg": round(float(np.mean(finish_deg)), 2) if finish_deg else None,
        "drive_time_s": round(float(np.mean(drive_s)), 3) if drive_s else None,
        "peak_handle_force_n": round(float(traj.handle_force.max()), 1),
        "mean_power_per_rower_w": round(mean_in / crew.n, 1),
        "blade_efficiency_pct": round(
            100 * (1 - float(np.trapezoid(p_loss, ts)) / float(np.trapezoid(p_rower, ts))), 2
        ),
        "momentum_balance_error_pct": round(float(momentum_err), 5),
        "power_balance_error_pct": round(float(power_err), 5),
        "strokes": int(max(catches.size - 1, 0)),
    }


def write_session(out_dir: Path, session: Session) -> Manifest:
    out_dir.mkdir(parents=True, exist_ok=True)
    for path, (kind, columns, comment) in session.stimulus.items():
        write_stimulus(out_dir / path, kind, columns, comment=comment)
    for path, (table, note) in session.calibration.items():
        _write_calibration(out_dir / path, table, note)
    write_truth(out_dir / "truth.parquet", session.truth, session.manifest)
    write_manifest(out_dir, session.manifest)
    return session.manifest


def _write_calibration(path: Path, columns: dict[str, np.ndarray], comment: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    with path.open("w") as fh:
        fh.write(f"# orac-calibration v1 generated by sim.scenario; {comment}\n")
        fh.write(",".join(names) + "\n")
        data = np.column_stack([np.asarray(columns[k], dtype=float) for k in names])
        fmt = ["%d" if np.issubdtype(np.asarray(columns[k]).dtype, np.integer) else "%.6g" for k in names]
        np.savetxt(fh, data, fmt=fmt, delimiter=",")


def generate(
    out_dir: Path,
    seconds: float = 30.0,
    rate_spm: float = 34.0,
    sample_rate_hz: float = 100.0,
    seed: int = 1,
    encoder_scale_m: float = DEFAULT_ENCODER_SCALE_M,
    *,
    scenario: str = "single-steady",
    boat: str = "1x",
    **options: Any,
) -> Manifest:
    """Write a scenario to ``out_dir`` and return its manifest (default: an elite men's single at
    steady race pace, 34 spm). ``options`` are passed to :func:`simulate`."""
    session = simulate(scenario, boat, seconds, rate_spm, sample_rate_hz, seed, encoder_scale_m, **options)
    return write_session(out_dir, session)
