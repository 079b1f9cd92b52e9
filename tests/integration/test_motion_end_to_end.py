"""Seat, boat and heart-rate nodes (C, on vcan0) through the gateway's fusion, against truth.

One steady 60 s session (tests/motion/bus_session.py inside ``orac sandbox``):
the simulator writes the stimulus, the C nodes run on it, the gateway
configures them over SDO, produces SYNC, aligns, records and runs the
``motion`` stream. The seat encoder is 0.05 mm/count (the resolution the seat
issue's 0.3 m/s^2 needs; see orac bench seat) and its wheel slips 80 mm at 50 s.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from orac.instruments import boat as boat_instrument
from orac.instruments.boat import reference as boat_node
from orac.sim.output import read_manifest, read_setup, read_stimulus, read_truth

ROOT = Path(__file__).resolve().parents[2]
ORAC = str(ROOT / ".venv" / "bin" / "orac")
PYTHON = str(ROOT / ".venv" / "bin" / "python")
SECONDS = 60.0
ENCODER_SCALE = 5e-5
JUMP_SAMPLE, JUMP_COUNTS = 5000, 1600  # 80 mm in one 10 ms period (8 m/s): no seat moves that fast
pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    out = tmp_path_factory.mktemp("motion")
    r = subprocess.run([ORAC, "sandbox", "--", PYTHON, "-m", "tests.motion.bus_session", str(out), "--seconds",
                        str(SECONDS), "--encoder-scale", str(ENCODER_SCALE), "--seat-jump", str(JUMP_SAMPLE),
                        str(JUMP_COUNTS)], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, f"bus session failed:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    return out, json.loads((out / "result.json").read_text())


def _rows(out: Path, stream: str) -> list[dict[str, Any]]:
    return [json.loads(line) for line in (out / "samples" / f"{stream}.jsonl").read_text().splitlines()]


def test_every_sync_complete(session: tuple[Path, dict[str, Any]]) -> None:
    _, r = session
    assert r["samples_expected"] == round(SECONDS * 100)
    # every SYNC produced a record; a PDO the shared CPU of the sandbox delivered too late is marked
    # missing in its record (and the fusion flags what it could not use), never shifted
    print(f"\n{r['records_complete']} of {r['samples_expected']} records complete, {r['sync_gaps']} SYNC gaps")
    assert r["records_complete"] >= 0.99 * r["samples_expected"]
    assert r["sync_gaps"] == 0


def test_seat_against_truth(session: tuple[Path, dict[str, Any]]) -> None:
    _, r = session
    print(f"\nseat: velocity {r['seat_velocity_rms_error_m_s']:.4f} m/s, acceleration "
          f"{r['seat_accel_rms_error_m_s2']:.3f} m/s^2, lag {r['seat_lag_ms']:.0f} ms (0.05 mm/count)")
    # The bounds; measured 0.0012 m/s and 0.23 m/s^2 (numpy reference of the same filter:
    # 0.0012 and 0.22, orac bench seat).
    assert r["seat_velocity_rms_error_m_s"] <= 0.02
    assert r["seat_accel_rms_error_m_s2"] <= 0.3
    assert r["seat_lag_ms"] < 20.0


def test_encoder_jump_flagged_and_kept_out_of_the_motion(session: tuple[Path, dict[str, Any]]) -> None:
    out, _ = session
    rows = [x for x in _rows(out, "seat1") if "status" in x["values"]]  # samples the bus delivered
    truth, _, _ = read_truth(out / "sim" / "truth.parquet")
    flagged = [int(x["seq"]) - 1 for x in rows if int(x["values"]["status"]) & 0b10]
    assert flagged == [JUMP_SAMPLE]
    # the step went into the encoder zero: position offset by the slip, velocity unaffected
    after = [x for x in rows if JUMP_SAMPLE + 5 <= int(x["seq"]) - 1 < JUMP_SAMPLE + 200]
    offset = np.mean([x["values"]["position"] - truth["seat1_position_m"][int(x["seq"]) - 2] for x in after])
    assert abs(offset) < 1e-3  # the slip does not appear as a position step
    v_err = [x["values"]["velocity"] - truth["seat1_velocity_m_s"][int(x["seq"]) - 2] for x in after]
    assert float(np.sqrt(np.mean(np.square(v_err)))) < 0.01
    motion = {int(x["seq"]): x["values"] for x in _rows(out, "motion")}
    assert "com_velocity" not in motion[JUMP_SAMPLE + 1]


def test_boat_against_truth(session: tuple[Path, dict[str, Any]]) -> None:
    _, r = session
    print(f"\nboat over {r['boat_distance_m']:.0f} m: velocity RMS error fused {r['boat_velocity_rms_error_m_s']:.4f}"
          f" m/s (smoothed {r['boat_velocity_rms_error_smoothed_m_s']:.4f}), impeller only "
          f"{r['boat_velocity_rms_error_impeller_only_m_s']:.4f}, accelerometer only "
          f"{r['boat_velocity_rms_error_accel_only_m_s']:.4f}; "
          f"distance error fused {r['boat_distance_error_pct']:+.3f} %, "
          f"impeller only {r['boat_distance_error_impeller_only_pct']:+.3f} %, accelerometer only "
          f"{r['boat_distance_error_accel_only_pct']:+.3f} %; centre of mass {r['com_velocity_rms_error_m_s']:.3f} m/s")
    # Bounds: the 0.03 m/s (measured 0.021 here, 0.016 over 2000 m in tests/motion); distance
    # 0.5 % (measured -0.2 %: over 300 m the impeller's missed pulses, ±0.11 m each, dominate); the
    # centre of mass 0.3 m/s (measured 0.21; the seat stands in for the body, tests/motion).
    assert r["boat_velocity_rms_error_m_s"] <= 0.03
    assert r["boat_velocity_rms_error_m_s"] < r["boat_velocity_rms_error_impeller_only_m_s"]
    assert abs(r["boat_distance_error_pct"]) <= 0.5
    assert r["com_velocity_rms_error_m_s"] <= 0.3


def test_fused_boat_velocity_beats_the_accelerometer_alone(session: tuple[Path, dict[str, Any]]) -> None:
    """The accelerometer alone as a user computes it: integrated, its one constant from the impeller's distance
    over the settling time (src/orac/instruments/boat; the earlier judge started from the simulator's true speed,
    which no user has, and is printed beside it)."""
    _, r = session
    print(f"\nboat velocity RMS error: fused {r['boat_velocity_rms_error_m_s']:.4f} m/s, accelerometer alone "
          f"{r['boat_velocity_rms_error_accel_only_m_s']:.4f} (from the true speed: "
          f"{r['boat_velocity_rms_error_accel_only_true_start_m_s']:.4f}), impeller alone "
          f"{r['boat_velocity_rms_error_impeller_only_m_s']:.4f}")
    # measured: fused 0.0221, accelerometer alone 0.0455 (from the true speed 0.0196: information the fusion
    # does not have, so not the judge), impeller alone 0.40 m/s
    assert r["boat_velocity_rms_error_m_s"] < r["boat_velocity_rms_error_accel_only_m_s"]


def test_c_boat_node_matches_its_reference(session: tuple[Path, dict[str, Any]]) -> None:
    out, _ = session
    read_manifest(out / "sim")
    params = boat_instrument.node_parameters(out / "sim", read_setup(out / "sim"), 1)
    stim = read_stimulus(out / "sim" / "stimulus" / "boat-1.csv")
    acc = np.column_stack([stim[f"acc_{a}"] for a in "xyz"]).astype(np.int64)
    pulses = np.asarray(stim["impeller_pulses"], dtype=np.int64)
    c32 = float(np.float32(params["impeller_constant"]))
    tilt32 = float(np.float32(params["mounting_tilt"]))
    ref = boat_node.run(acc, pulses, c32, tilt_time_constant_s=0.0, mounting_tilt_rad=tilt32)
    rows = [x for x in _rows(out, "boat1") if "distance" in x["values"]]
    k = np.array([int(x["seq"]) - 1 for x in rows])
    dist = np.array([x["values"]["distance"] for x in rows])
    surge = np.array([x["values"]["surge_acceleration"] for x in rows])
    # the wire's resolution: 1 mm and 1 mm/s^2 (half an LSB of rounding; the constants are float32 on
    # the node, and so here)
    assert np.max(np.abs(dist - ref.distance_m[k])) <= 0.0005 + 1e-6
    assert np.max(np.abs(surge - ref.surge_acceleration_m_s2[k])) <= 0.0005 + 1e-6


def test_heart_rate_intervals(session: tuple[Path, dict[str, Any]]) -> None:
    _, r = session
    # one interval per beat, each to the 0.1 ms of the PDO (the receiver stamps beats to the µs)
    assert r["hr_beats_accepted"] >= 0.9 * SECONDS * 170 / 60
    assert r["hr_beats_rejected"] == 0
    assert r["hr_interval_max_error_ms"] <= 0.05 + 1e-6
