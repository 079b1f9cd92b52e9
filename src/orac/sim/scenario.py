"""Scenarios: named simulated sessions, written as truth + stimulus + calibration data.

A scenario is a crew programme (rate, pressure and stroke length through
time) run through the physical model of :mod:`orac.sim.model`, with the 3-D oar
motion, boat pitch and heave added, and every instrument read through its
sensor model (:mod:`orac.sim.sensors`).

Nodes, their names and ids: one node per instrument instance (DESIGN §2), the crew
model's (:mod:`orac.protocol.crew`); the stimulus of node ``<kind><instance>`` is
``stimulus/<kind>-<instance>.csv``.

Truth columns are named ``boat_*``, ``seat{s}_*``, ``rower{s}_*``,
``stretcher{s}_*``, ``hr{s}_*``, ``oar{o}_*`` and ``oarlock{o}_*``; every
column's unit and meaning is in the Arrow field metadata. Oar numbering: see
:mod:`orac.sim.boats`.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import zlib
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from orac.sim import field as fx
from orac.sim import sensors as sn
from orac.sim.boats import BOAT_TYPES, BOATS, G_M_S2, WATER_DENSITY_KG_M3, Crew, make_crew, oar_layout
from orac.sim.model import Programme, RowingModel, Trajectory, plan_strokes, smoothstep
from orac.sim.output import Column, Manifest, NodeStimulus, write_manifest, write_stimulus, write_truth

# metres per count: a 0.05 mm magnetic strip/encoder, the resolution the seat's acceleration
# estimate needs to reach 0.3 m/s² RMS (orac bench seat: 0.37 m/s² at 0.1 mm, 0.22 at 0.05 mm)
DEFAULT_ENCODER_SCALE_M = 5e-5

# Waterline length and beam (m) for the hydrostatic pitch stiffness.
_WATERLINE = {"1x": (7.6, 0.29), "2x": (9.5, 0.36), "2-": (9.5, 0.36), "2+": (9.8, 0.37), "4x": (12.0, 0.47),
              "4-": (12.0, 0.47), "4+": (12.4, 0.48), "8+": (16.8, 0.56)}  # fmt: skip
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
    setup: dict[str, Any] = dataclasses.field(default_factory=dict)  # what a user knows (setup.json)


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
    field: fx.Field | None = None,
) -> Session:
    """Run a scenario in memory (see :func:`generate` to write it). ``second_accelerometer_m``: give each oar
    attitude node a second loom accelerometer there (oar frame, from the pin; eq. 4.87). ``field``: the
    second-order physics of :mod:`orac.sim.field` (default: the ideal field, none of it)."""
    fld = fx.IDEAL if field is None else field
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
    programme = _field_programme(spec.build(rate, seconds, pressure), fld, seconds)
    crew = make_crew(boat, _rng(seed, "crew"))
    fs = sample_rate_hz
    warm = spec.warmup_s
    t_begin = -round(warm * fs) / fs
    variability = fld.scale("stroke_variability")
    plan = plan_strokes(crew, programme, t_begin, seconds, _rng(seed, "plan"),
                        jitter_s=0.004 + fld.amount("stroke_variability"), force_jitter=0.03 + 0.04 * variability)
    if variability:
        jitter = _rng(seed, "field-stroke_variability").normal(1.0, 0.03 * variability, plan.length.shape)
        plan.length = np.clip(plan.length * jitter, 0.5, 1.0)
    model = _field_model(crew, current_m_s, fld, seed)
    v0 = 0.0 if programme.start_from_rest else None
    # clock_drift: the SYNC producer's crystal; the estimators keep the nominal rate fs
    drift = fld.amount("clock_drift") * 1e-6 * float(_rng(seed, "field-clock_drift").uniform(-1, 1))
    fs_true = fs * (1.0 + drift)
    traj = model.run(plan, 0.0, n, fs_true, warmup_s=warm, substeps=substeps, v0=v0, progress=progress)
    t = np.arange(n) / fs_true
    truth, stim, cal, instances = _instrument(crew, model, traj, t, programme, suite, seed, calibration, fld)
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
        "crew_layout": crew.boat.layout.describe(),
        "calibration_files": sorted(cal), "summary": summary, "field": fld.describe(),
        "sync_period_true_s": 1.0 / fs_true,
    }  # fmt: skip
    nodes = [NodeStimulus(kind, inst, node_id, path) for path, (kind, inst, node_id) in _node_entries(crew).items()]
    manifest = Manifest(scenario=scenario, seed=seed, sample_rate_hz=fs, n_samples=n, parameters=params, nodes=nodes)
    summary["field"] = fld.preset
    if calibration:
        cal["calibration/boat-1-course.csv"] = _course_record(boat, fs, seed, suite, fld)
    setup = user_setup(crew, manifest, suite, fld, seed, sorted(cal))
    return Session(manifest, truth, stim, cal, summary, setup)


COURSE_M = 500.0  # a surveyed course between two buoys (+-0.25 m), rowed with a flying start
RIG_TOLERANCE_M = {"oar_length_m": 0.002, "inboard_m": 0.002, "hand_from_end_m": 0.010,
                   "blade_centre_from_tip_m": 0.020}  # a tape's, the grip's and the data sheet's (orac.sim.field)
LOOM_CLUSTER_TOLERANCE_M = 0.005
LOOM_IRON_FRACTION = (0.1 / 0.25) ** 3  # the gate's iron at the loom cluster: a dipole at 0.25 m vs the rigger's 0.1


def _field_programme(programme: Programme, fld: fx.Field, seconds: float) -> Programme:
    """rate_changes (start, settle, sprint) and fatigue (pressure falling) on top of the scenario's programme."""
    boost, tired = fld.amount("rate_changes"), fld.amount("fatigue")
    if not boost and not tired:
        return programme
    rate0, press0 = programme.rate_spm, programme.pressure

    def rate(t: float) -> float:
        sprint = float(smoothstep(np.array([(t - 0.85 * seconds) / (0.05 * seconds)]))[0][0])
        return rate0(t) + boost * (math.exp(-max(t, 0.0) / 10.0) + sprint)

    def press(t: float) -> float:
        return press0(t) * (1.0 - tired * max(t, 0.0) / 600.0)

    return replace(programme, rate_spm=rate, pressure=press)


def _field_model(crew: Crew, current_m_s: float, fld: fx.Field, seed: int) -> RowingModel:
    """current_wind: a current varying along the course (with a 60 s period as the boat moves) and wind."""
    if not fld.on("current_wind"):
        return RowingModel(crew, current_m_s)
    rng = _rng(seed, "field-current_wind")
    sd = fld.amount("current_wind")
    mean, phase = current_m_s + float(rng.normal(0.0, sd)), float(rng.uniform(0, 2 * np.pi))
    wind = float(rng.normal(0.0, 2.0 * fld.scale("current_wind")))

    def current(t: float) -> float:
        return mean + 0.5 * sd * math.sin(2 * math.pi * t / 60.0 + phase)

    return RowingModel(crew, mean, current=current, wind_m_s=wind, air_cda_m2=0.35)


def _course_record(boat: str, fs: float, seed: int, suite: sn.SensorSuite,
                   fld: fx.Field) -> tuple[dict[str, np.ndarray], str]:
    """The impeller's calibration row: the same crew and impeller over a surveyed 500 m in still water at 30 spm
    (no current; weed cleared first), as ``orac calibrate boat --course-m --pulses`` takes it."""
    still = fx.Field(fld.preset, {**fld.scales, "current_wind": 0.0, "impeller_fouling": 0.0, "rate_changes": 0.0})
    s = simulate("steady", boat, 150.0, 30.0, fs, seed, suite=suite, calibration=False, field=still)
    d = np.asarray(s.truth["boat_distance_m"].values)
    pulses = np.asarray(s.stimulus["stimulus/boat-1.csv"][1]["impeller_pulses"][0])
    k0, k1 = int(np.searchsorted(d, 20.0)), int(np.searchsorted(d, 20.0 + COURSE_M))
    if k1 >= len(d):
        raise ValueError("the calibration row did not cover the course")
    return ({"course_m": np.array([COURSE_M]), "pulses": np.array([int(pulses[k1] - pulses[k0])])},
            "impeller calibration: pulses counted over a surveyed 500 m course in still water, 30 spm, flying start")


def user_setup(crew: Crew, manifest: Manifest, suite: sn.SensorSuite, fld: fx.Field, seed: int,
               calibration_files: list[str]) -> dict[str, Any]:
    """What a user knows of this boat (``setup.json``): the rig as measured (rig_tolerance), data-sheet values,
    the node list, the calibration records. Nothing here is read from the truth of the instruments."""
    rig = asdict(crew.boat.rigging)
    rng = _rng(seed, "field-rig_tolerance")
    scale = fld.scale("rig_tolerance")
    for key, tol in RIG_TOLERANCE_M.items():
        rig[key] = round(float(rig[key] + scale * rng.normal(0.0, tol)), 4)
    return {
        "format": "orac-setup v1", "boat_type": crew.boat.boat_type, "sample_rate_hz": manifest.sample_rate_hz,
        "n_samples": manifest.n_samples, "rig": rig, "rig_tolerance_m": dict(RIG_TOLERANCE_M),
        "oars": manifest.parameters["oars"], "encoder_scale_m": suite.encoder_scale_m,
        "impeller_metres_per_pulse_nominal": suite.impeller.metres_per_pulse,
        "loom_cluster_m": list(suite.loom_cluster_m), "loom_cluster_tolerance_m": LOOM_CLUSTER_TOLERANCE_M,
        "loom_second_accelerometer_m": (list(suite.loom_second_accelerometer_m)
                                        if suite.loom_second_accelerometer_m is not None else None),
        "oarlock_rig_hang_from_tip_m": 0.25, "calibration_files": calibration_files,
        "nodes": [asdict(nd) for nd in manifest.nodes],
    }  # fmt: skip


def _node_entries(crew: Crew) -> dict[str, tuple[str, int, int]]:
    return {f"stimulus/{n.kind}-{n.instance}.csv": (n.kind, n.instance, n.node_id) for n in crew.boat.layout.nodes()}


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
    fld: fx.Field = fx.IDEAL,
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

    def frng(name: str) -> np.random.Generator:  # one stream per effect and instance (orac.sim.field)
        return _rng(seed, f"field-{name}")

    d_temp = fx.temperature_change(t)  # K from the bench's temperature
    # sync_jitter: every node samples a common SYNC delay (waiting behind a frame) plus its own latch latency
    common_delay = frng("sync_jitter").uniform(0.0, fld.amount("sync_jitter"), n)

    def latch_delay(node: str) -> np.ndarray:
        """How late each node's sample instant is after the producer's SYNC slot: the common wait behind a
        frame plus its own interrupt latency (the node samples where it latches its microsecond counter)."""
        if not fld.on("sync_jitter"):
            return np.zeros(n)
        own: np.ndarray = frng(f"sync_jitter-{node}").normal(0.0, 2e-6 * fld.scale("sync_jitter"), n)
        out: np.ndarray = common_delay + own
        return out

    def late(x: np.ndarray, node: str) -> np.ndarray:
        if not fld.on("sync_jitter"):
            return x
        return fx.late(x, latch_delay(node), fs)

    def latch_us(node: str) -> np.ndarray:
        """The node's free-running microsecond counter latched at each SYNC (DESIGN section 3), in its own
        crystal's time (clock_drift), from an arbitrary start, modulo 2^31 (the stimulus holds int32)."""
        ppm = fld.amount("clock_drift") * float(frng(f"clock_drift-{node}").uniform(-1, 1))
        start = float(_rng(seed, f"{node}-counter-start").integers(0, 1 << 30))
        ticks = np.round(start + (t - t[0] + latch_delay(node)) * (1.0 + ppm * 1e-6) * 1e6).astype(np.int64)
        out: np.ndarray = ticks % (1 << 31)
        return out

    # oar_inertia and centre_of_pressure: the handle force that drives the model's blade force
    if fld.on("oar_inertia") or fld.on("centre_of_pressure"):
        span = math.radians(rig.finish_angle_deg - rig.catch_angle_deg)
        progress = np.clip((traj.theta - math.radians(rig.catch_angle_deg)) / span, 0.0, 1.0)
        shift = fld.amount("centre_of_pressure") * (1.0 - 2.0 * progress) * traj.in_drive
        traj.handle_force = (traj.blade_force * (model.l_out + shift)
                             + fld.amount("oar_inertia") * traj.theta_accel) / model.l_in  # fmt: skip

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
    drift = np.concatenate([[0.0], np.cumsum(0.5 * (traj.v_current[1:] + traj.v_current[:-1]) * np.diff(t))])
    col("boat_water_speed_m_s", v - traj.v_current, "m/s", "hull speed through the water (what the impeller sees)")
    col("boat_water_distance_m", traj.x_boat - traj.x_boat[0] - drift, "m", "distance through the water")
    col("current_m_s", traj.v_current, "m/s", "water current along the course (+ = following)")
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
    # boat_motion: roll, yaw wander and pitch chop on top of the crew's pitch; the hull turns gravity and the
    # Earth field in its frame and every point off its axes accelerates (omega in the boat frame, small angles)
    motion = frng("boat_motion")
    sd = math.radians(fld.amount("boat_motion"))
    roll, roll_rate, roll_acc = fx.band_noise(t, sd, 0.3, 1.0, motion)
    yaw, yaw_rate, yaw_acc = fx.band_noise(t, sd / 3, 0.1, 0.4, motion)
    chop, chop_rate, chop_acc = fx.band_noise(t, sd / 5, 1.2, 1.8, motion)
    col("boat_roll_rad", roll, "rad", "hull roll, starboard down positive (field effect boat_motion)")
    col("boat_yaw_rad", yaw, "rad", "hull yaw from the course, to port positive (field effect boat_motion)")
    omega_b = np.column_stack([roll_rate, -chop_rate, yaw_rate])
    omega_b_dot = np.column_stack([roll_acc, -chop_acc, yaw_acc])

    def turning(r: np.ndarray) -> np.ndarray:
        """Acceleration (boat frame) of a point ``r`` (boat frame, from the centre) from the hull's rotation."""
        out: np.ndarray = np.cross(omega_b_dot, r) + np.cross(omega_b, np.cross(omega_b, r))
        return out

    if fld.on("boat_motion"):
        rb = _rot_z(yaw) @ _rot_y(-(pitch + chop)) @ _rot_x(roll)
        f_boat = np.einsum("nji,nj->ni", rb, np.column_stack([a, np.zeros(n), heave_acc + g]))
        b_boat = np.einsum("nji,j->ni", rb, b_h)
    boat_acc = sn.Triad.draw(suite.boat_acc, _rng(seed, "boat-1-draw"))
    if fld.on("accel_tilt"):  # glued by eye on a curved skin
        tilt_rng = frng("accel_tilt")
        e = np.radians(fld.amount("accel_tilt")) * tilt_rng.normal(0.0, 1.0, 2)
        boat_acc = replace(boat_acc, mount=_rot_y(np.array([e[0]]))[0] @ _rot_x(np.array([e[1]]))[0] @ boat_acc.mount)
    noise = _rng(seed, "boat-1-noise")
    f_boat_node = f_boat + turning(np.array([-1.5, 0.0, 0.05])) if fld.on("boat_motion") else f_boat
    acc_codes = boat_acc.read(late(f_boat_node, "boat"), noise)
    gain = None
    if fld.on("impeller_slip") or fld.on("impeller_fouling"):
        v0 = fld.amount("impeller_slip")
        vw = np.abs(cols["boat_water_speed_m_s"].values)
        gain = np.where(vw > v0, 1.0 - v0 / np.maximum(vw, 1e-9), 0.0) if v0 > 0 else np.ones(n)
        weed_at = t[0] + float(frng("impeller_fouling").uniform(0.1, 0.9)) * (t[-1] - t[0])
        gain = gain * np.where(t >= weed_at, 1.0 - fld.amount("impeller_fouling"), 1.0)
    pulses = sn.impeller_pulses(late(cols["boat_water_distance_m"].values, "boat"), suite.impeller, noise, gain)
    if calibration:  # 10 s at rest on the water before the session, the boat trimmed a little differently
        trim = np.radians(0.2 * fld.scale("accel_tilt")) * frng("accel_tilt-rest").normal(0.0, 1.0, 2)
        r_trim = _rot_y(np.array([-trim[0]]))[0] @ _rot_x(np.array([trim[1]]))[0]
        still = boat_acc.read(np.tile(r_trim.T @ np.array([0.0, 0.0, g]), (round(10 * fs), 1)),
                              _rng(seed, "boat-1-rest"))
        cal["calibration/boat-1-rest.csv"] = ({"sample": np.arange(len(still)), "acc_x": still[:, 0],
                                               "acc_y": still[:, 1], "acc_z": still[:, 2]},
                                              f"boat node at rest on the water, crew still, 10 s: raw codes, "
                                              f"LSB {sn.ACC_LSB!r} m/s^2")  # fmt: skip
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
        counts = sn.encoder_counts(late(traj.seat[i], f"seat-{s}"), suite.encoder_scale_m)
        if fld.on("encoder_missed_counts"):  # missed counts accumulate in the direction of travel
            step = np.diff(counts, prepend=counts[0])
            missed = frng(f"encoder_missed_counts-{s}").binomial(np.abs(step), min(fld.amount("encoder_missed_counts"),
                                                                                    1.0))  # fmt: skip
            counts = counts - np.cumsum(np.sign(step) * missed)
        col(f"seat{s}_encoder_counts", counts, "counts", "encoder reading (what the node sees)")
        stim[f"stimulus/seat-{s}.csv"] = ("seat", {"encoder_counts": (counts, "counts"),
                                                   "sync_latch_us": (latch_us(f"seat-{s}"), "us")},
                                          f"encoder scale {suite.encoder_scale_m} m/count; sync_latch_us: the "
                                          f"node's microsecond counter latched at the SYNC, where the encoder is "
                                          f"sampled (modulo 2^31)")  # fmt: skip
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
        # stretcher_drift: installation preload and a tempco per channel, unknown to the grid calibration
        drift_rng = frng(f"stretcher_drift-{s}")
        preload = drift_rng.normal(0.0, fld.amount("stretcher_drift"), 6)
        tempco = drift_rng.normal(0.0, 0.3e-3 * fld.scale("stretcher_drift"), 6)
        plate_extra = preload[None, :] + d_temp[:, None] * tempco[None, :]
        loads = late(np.column_stack([f_foot / g, cof_x * 100, cof_y * 100, shear / g]), f"stretcher-{s}")
        codes = plate.read(loads[:, 0], loads[:, 1], loads[:, 2], loads[:, 3], pn, plate_extra)
        if calibration:  # feet out of the shoes before the session: what the node's tare averages
            zero = np.zeros(round(5 * fs))
            unloaded = plate.read(zero, zero, zero, zero, _rng(seed, f"stretcher-{s}-rest"),
                                  preload[None, :] + float(fx.temperature_change(0.0)) * tempco[None, :])
            cal[f"calibration/stretcher-{s}-rest.csv"] = (
                {"sample": np.arange(len(zero)), **{f"ch{j + 1}": unloaded[:, j] for j in range(6)}},
                f"foot plate unloaded in the boat before the session, 5 s: channel codes, LSB {sn.PLATE_LSB_V!r} V")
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
        if fld.on("clock_drift"):  # the node times the beat's age with its own crystal
            ppm = fld.amount("clock_drift") * float(frng(f"clock_drift-hr-{s}").uniform(-1, 1))
            age = np.where(age >= 0, np.round(age * (1 + 1e-6 * ppm)), age).astype(np.int64)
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
        col(f"oarlock{o}_pin_force_rate_n_s", traj.handle_force_rate[i] * (1.0 + model.l_in / model.l_out), "N/s",
            f"oarlock {o} pin force's time derivative (eq. 1.1 with the blade force f_hand l_in / l_out)")

        bridge = sn.Bridge.draw(suite.bridge, _rng(seed, f"oarlock-{o}-draw"))
        bn = _rng(seed, f"oarlock-{o}-noise")
        instances[f"oarlock-{o}"] = asdict(bridge)
        # What the pin's bridge carries (orac.sim.field): the gate's clearance, the catch's ring, hysteresis, creep,
        # the vertical force's cross-talk; then offsets in volts (installation preload, temperature)
        sensed = late(f_lock, f"oarlock-{o}")
        sc = fld.scale("gate_backlash")
        sensed = fx.contact(sensed, 15.0 * sc, 2.0 * sc)
        catch_ring = fx.ring(t, [c for c in traj.catches[i] if c >= t[0]], 12.0, 0.05)
        sensed = sensed + 5.0 * fld.scale("catch_vibration") * catch_ring
        sensed = fx.play(sensed, fld.amount("bridge_hysteresis"))
        if fld.on("bridge_creep"):
            sensed = sensed + fld.amount("bridge_creep") * fx.lag(sensed, 300.0, fs)
        vertical = 15.0 + f_lock * np.sin(att["tilt"])
        sensed = sensed + fld.amount("bridge_cross_axis") * vertical
        sensed = sensed * (1.0 + 1e-4 * fld.scale("oarlock_temperature") * d_temp)
        preload_n = fld.amount("installation_offset") * float(frng(f"installation_offset-{o}").normal())
        bridge_extra = bridge.c1_v_per_n * (preload_n + fld.amount("oarlock_temperature") * d_temp)
        gate = fx.play(np.degrees(late(sweep, f"oarlock-{o}")), fld.amount("gate_backlash") / 2)
        stim[f"stimulus/oarlock-{o}.csv"] = (
            "oarlock",
            {
                "bridge_code": (bridge.read(sensed, t, bn, bridge_extra), "code"),
                "sweep_code": (bridge.read_sweep(gate, bn), "code"),
            },
            f"bridge LSB {sn.BRIDGE_LSB_V!r} V, V = C0 + C1 f + C2 f^2; sweep (code-32768)*{sn.SWEEP_LSB_DEG!r} deg",
        )  # fmt: skip
        if calibration:
            cal[f"calibration/oarlock-{o}-rig.csv"] = (bridge.calibration_rig(bn, lever_ratio),
                                                       f"hung-mass calibration (thesis 2.5), bridge LSB "
                                                       f"{sn.BRIDGE_LSB_V!r} V")  # fmt: skip
            # the oar unloaded in the gate before the session (blade flat on the water, hands off): a tare
            t0 = np.zeros(round(5 * fs))
            d0 = float(fx.temperature_change(0.0))
            rest_v = bridge.c1_v_per_n * (preload_n + fld.amount("oarlock_temperature") * d0
                                          + fld.amount("bridge_cross_axis") * 15.0)  # fmt: skip
            cal[f"calibration/oarlock-{o}-rest.csv"] = (
                {"sample": np.arange(len(t0)), "bridge_code": bridge.read(t0, t0, _rng(seed, f"oarlock-{o}-rest"),
                                                                          rest_v)},
                f"oar unloaded in the gate before the session, 5 s (tare window): bridge LSB {sn.BRIDGE_LSB_V!r} V")

        # Attitude clusters: rigger cluster at the pin (boat motion only), loom cluster on the oar.
        sm = np.diag([float(side), float(side), 1.0])
        pin = np.array([0.0, side * rig.span_m / 2, rig.pin_height_m])  # boat frame
        f_rig = (f_boat + turning(pin) if fld.on("boat_motion") else f_boat) @ sm
        b_rig = b_boat @ sm
        rot = oar_rotation(side, sweep, att["tilt"], att["feather"])
        # lever_arm_tolerance: where the loom cluster really sits (the user knows the nominal r_u to a tape's +-5 mm)
        r_true = r_u + fld.amount("lever_arm_tolerance") * frng(f"lever_arm_tolerance-{o}").normal(0.0, 1.0, 3)
        r_rig = np.einsum("nij,j->ni", rot, r_true)
        a_rot = np.cross(omega_dot, r_rig) + np.cross(omega, np.cross(omega, r_rig))  # eq. 4.67-4.68
        if fld.on("boat_motion"):  # the hull's rotation at the loom, and its Coriolis term with the oar's
            w_b, w_b_dot = omega_b @ sm, omega_b_dot @ sm
            a_rot = a_rot + np.cross(w_b_dot, r_rig) + np.cross(w_b, np.cross(w_b, r_rig))
            a_rot = a_rot + 2 * np.cross(w_b, np.cross(omega, r_rig))  # fmt: skip
        # boat_iron: the rigger's and gate's iron, fixed in the boat (the loom cluster sees LOOM_IRON_FRACTION of it)
        # and in
        # the oar (its fittings); soft iron distorts the field at the rigger cluster
        iron = frng(f"boat_iron-{o}")
        hard_rig = fld.amount("boat_iron") * iron.normal(0.0, 1.0, 3)
        soft_rig = np.eye(3) + 0.02 * fld.scale("boat_iron") * iron.normal(0.0, 1.0, (3, 3))
        hard_oar = 0.3 * fld.amount("boat_iron") * iron.normal(0.0, 1.0, 3)
        f_oar = np.einsum("nji,nj->ni", rot, f_rig + a_rot)
        b_oar = np.einsum("nji,nj->ni", rot, b_rig + hard_rig * LOOM_IRON_FRACTION) + hard_oar  # fmt: skip
        b_rig_seen = b_rig @ soft_rig.T + hard_rig
        if fld.on("shaft_bending"):  # the loom cluster turns with the bent shaft: the blade trails the pin
            bend = -side * fld.amount("shaft_bending") * f_blade
            cb, sb = np.cos(bend), np.sin(bend)
            f_oar = np.column_stack([cb * f_oar[:, 0] + sb * f_oar[:, 1], -sb * f_oar[:, 0] + cb * f_oar[:, 1],
                                     f_oar[:, 2]])  # fmt: skip
            b_oar = np.column_stack([cb * b_oar[:, 0] + sb * b_oar[:, 1], -sb * b_oar[:, 0] + cb * b_oar[:, 1],
                                     b_oar[:, 2]])  # fmt: skip
        if fld.on("catch_vibration"):  # the shaft's first bending mode, across the loom (the face normal)
            f_oar = f_oar.copy()
            f_oar[:, 0] += fld.amount("catch_vibration") * catch_ring
        col(f"oar{o}_loom_cluster_x_m", np.full(n, r_true[0]), "m", "true loom cluster position, oar frame x")
        col(f"oar{o}_loom_cluster_y_m", np.full(n, r_true[1]), "m", "true loom cluster position, oar frame y")
        col(f"oar{o}_loom_cluster_z_m", np.full(n, r_true[2]), "m", "true loom cluster position, oar frame z")
        dn = _rng(seed, f"oarangle-{o}-draw")
        triads = {"oar_mag": sn.Triad.draw(suite.mag, dn), "oar_acc": sn.Triad.draw(suite.acc, dn),
                  "rig_mag": sn.Triad.draw(suite.mag, dn), "rig_acc": sn.Triad.draw(suite.acc, dn)}  # fmt: skip
        # A cluster's magnetometer and accelerometer share one enclosure, so one mounting rotation:
        # their misalignment relative to the enclosure is in their axes (which the 12-orientation
        # calibration of 4.10.2 measures), the enclosure's on the oar or rigger is common to both.
        for cluster in ("oar", "rig"):
            triads[f"{cluster}_acc"] = replace(triads[f"{cluster}_acc"], mount=triads[f"{cluster}_mag"].mount)
        an = _rng(seed, f"oarangle-{o}-noise")
        inputs = {"oar_mag": b_oar, "oar_acc": f_oar, "rig_mag": b_rig_seen, "rig_acc": f_rig}
        inputs = {name: late(x, f"oarangle-{o}") for name, x in inputs.items()}
        # cluster_temperature: offset tempcos of each sensor, from the bench's temperature
        trng = frng(f"cluster_temperature-{o}")
        drifts = {name: trng.normal(0.0, fld.amount("cluster_temperature") if "acc" in name
                                    else 0.03 * fld.scale("cluster_temperature"), 3) for name in triads}  # fmt: skip
        readings = {name: triads[name].read(inputs[name], an, d_temp[:, None] * drifts[name][None, :])
                    for name in triads}  # fmt: skip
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
            "loom_cluster_m": r_true.tolist(),
            "rig_hard_iron_ut": hard_rig.tolist(), "rig_soft_iron": soft_rig.tolist(),
            "oar_hard_iron_ut": hard_oar.tolist(),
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
            # mark_errors: each pose is held against a mark drawn by hand, and the boat at the dock is trimmed
            marks = frng(f"mark_errors-{o}")
            rots = [r @ sn._small_rotation(marks, fld.amount("mark_errors") / np.sqrt(3)) for r in rots]
            trim = np.radians(0.5 * fld.scale("mark_errors")) * frng("mark_errors-trim").normal(0.0, 1.0, 2)
            r_trim = _rot_y(np.array([-trim[0]]))[0] @ _rot_x(np.array([trim[1]]))[0]
            mag_rest, acc_rest = (r_trim.T @ b_h) @ sm, (r_trim.T @ np.array([0.0, 0.0, g])) @ sm
            rest = {"mag": mag_rest + hard_rig * LOOM_IRON_FRACTION, "acc": acc_rest,
                    "rig_mag": soft_rig @ mag_rest + hard_rig}
            d0 = float(fx.temperature_change(0.0))
            offsets = {name: d0 * drifts[name] + (hard_oar if name == "oar_mag" else 0.0) for name in triads}
            mdata = sn.mount_alignment_data(triads, rots, rest, mn, extra=offsets)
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
            # A compass swing at the dock: the boat turned through a full circle in ~10 deg steps (headings not
            # recorded), the oar held square; what the in-boat hard-iron calibration fits (its own stream)
            sw = _rng(seed, f"oarangle-{o}-swing")
            steps = 36
            swing: dict[str, list[np.ndarray]] = {"step": [], "sample": [], **{name: [] for name in triads}}
            for k in range(steps):
                psi = np.radians(360.0 * k / steps + float(sw.uniform(-3, 3)))
                turn = _rot_z(np.array([psi]))[0]
                mag = (r_trim.T @ (turn.T @ b_h)) @ sm
                fields = {"rig_mag": soft_rig @ mag + hard_rig, "oar_mag": mag + hard_rig * LOOM_IRON_FRACTION,
                          "rig_acc": acc_rest, "oar_acc": acc_rest}  # fmt: skip
                swing["step"].append(np.full(50, k))
                swing["sample"].append(np.arange(50))
                for name, triad in triads.items():
                    swing[name].append(triad.read(np.tile(fields[name], (50, 1)), sw, offsets[name]))
            sflat: dict[str, np.ndarray] = {"step": np.concatenate(swing["step"]),
                                            "sample": np.concatenate(swing["sample"])}  # fmt: skip
            for name in triads:
                codes = np.concatenate(swing[name])
                for j, ax in enumerate("xyz"):
                    sflat[f"{name}_{ax}"] = codes[:, j]
            cal[f"calibration/oarangle-{o}-swing.csv"] = (
                sflat, "compass swing at the dock: the boat turned through 360 deg in 36 steps of ~10 deg (headings "
                "not recorded), oar held square in the gate, 50 samples per step: raw codes of both clusters")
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
    """Write the session: what a user has (``setup.json``, ``stimulus/``, ``calibration/``) and truth
    (``scenario.json``, ``truth.parquet``: read only by the evaluation)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "setup.json").write_text(json.dumps(session.setup, indent=2, sort_keys=True) + "\n")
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
        fh.write(f"# orac-calibration v1 generated by orac.sim.scenario; {comment}\n")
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
