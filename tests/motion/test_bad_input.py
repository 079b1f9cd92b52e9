"""Bad input gives flagged samples and a clear status, never a silently wrong speed.

Faults injected into the simulator's raw stimulus, through the nodes' reference
conditioning (the C nodes flag the same; nodes/tests/test_boat_conditioning.c)
and the gateway's fusion: an impeller that stops sending pulses, an
accelerometer stuck at a rail, both at once, and a seat-encoder jump.
"""

from __future__ import annotations

import numpy as np
import pytest

from orac.gateway import fusion
from tests.motion import harness as h

IMPELLER_STOP = (2000, 2500)  # samples: 20-25 s the impeller sends nothing (its pulses are lost)
ACCEL_RAIL = (3000, 3500)  # 30-35 s the accelerometer's x axis sits at +full scale
BOTH = (4000, 4500)  # 40-45 s both
ENCODER_JUMP = 1500  # 15 s: the seat wheel slips 80 mm


def _mutate(acc: np.ndarray, pulses: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    acc, pulses, counts = acc.copy(), pulses.copy(), counts.copy()
    for a, b in (IMPELLER_STOP, BOTH):
        lost = pulses[b] - pulses[a]
        pulses[a:b] = pulses[a]
        pulses[b:] -= lost
    for a, b in (ACCEL_RAIL, BOTH):
        acc[a:b, 0] = 32767
    counts[ENCODER_JUMP:] += 800
    return acc, pulses, counts


@pytest.fixture(scope="module")
def faulty() -> tuple[h.Prepared, list[dict[str, float] | None]]:
    p = h.prepare(seconds=55.0, seed=8, mutate=_mutate)
    proc = fusion.processor_for(h.config())
    assert proc is not None
    return p, fusion.replay(p.records, proc)


def _flags(out: list[dict[str, float] | None], k: int) -> list[str]:
    o = out[k + 1]  # the stream lags the seat by one sample: record k+1 describes SYNC k
    assert o is not None
    return fusion.flag_names(o["status"])


def _error(p: h.Prepared, out: list[dict[str, float] | None], a: int, b: int) -> float:
    idx, v = h.stream(out, "velocity", 1)
    ok = (idx >= a) & (idx < b)
    return h.rms(v[ok] - p.truth["boat_velocity_m_s"][idx[ok]])


def test_impeller_that_stops(faulty: tuple[h.Prepared, list[dict[str, float] | None]]) -> None:
    p, out = faulty
    a, b = IMPELLER_STOP
    flagged = [k for k in range(a, b) if "impeller_unused" in _flags(out, k)]
    # the node reports the stop after its 0.25 s maximum pulse gap; from then on it is not used
    assert flagged and flagged[0] <= a + 30 and len(flagged) >= (b - a) - 30
    assert any("impeller_reanchored" in _flags(out, k) for k in range(b, b + 150))
    during, after = _error(p, out, a, b), _error(p, out, b + 200, b + 500)
    print(f"\nimpeller stopped 5 s: speed error {during:.3f} m/s during (accelerometer only), {after:.3f} after")
    # flagged throughout; measured 0.14 and 0.10 m/s (the re-anchored filter settles again over ~5 s,
    # as at the start; 0.10 and 0.07 with the bias prior of 0.01 m/s^2, which in the typical field let a
    # dock-to-rowing trim bias integrate to 0.2 m/s): bounds with room, far below the 5 m/s a frozen
    # impeller would imply
    assert during < 0.2 and after < 0.15


def test_accelerometer_at_a_rail(faulty: tuple[h.Prepared, list[dict[str, float] | None]]) -> None:
    p, out = faulty
    a, b = ACCEL_RAIL
    assert all("accel_unused" in _flags(out, k) for k in range(a, b))
    assert not any("accel_unused" in _flags(out, k) for k in range(b + 5, b + 100))
    # the speed rests on the impeller alone: flagged, still reported, no wild values
    idx, v = h.stream(out, "velocity", 1)
    ok = (idx >= a) & (idx < b)
    assert np.all(np.abs(v[ok] - p.truth["boat_velocity_m_s"][idx[ok]]) < 1.5)
    assert _error(p, out, b + 300, b + 500) < 0.05


def test_no_sensor_left_withholds_the_speed(faulty: tuple[h.Prepared, list[dict[str, float] | None]]) -> None:
    _, out = faulty
    a, b = BOTH
    assert all("dead_reckoning" in _flags(out, k) for k in range(a + 60, b))  # the node: 0.25 s after the last pulse
    withheld = [k for k in range(a, b) if "speed_withheld" in _flags(out, k)]
    assert withheld and withheld[0] <= a + 60 + 200  # 2 s of prediction at most, then no speed at all
    assert all("velocity" not in (out[k + 1] or {}) for k in withheld)


def test_encoder_jump_withholds_the_centre_of_mass(faulty: tuple[h.Prepared, list[dict[str, float] | None]]) -> None:
    _, out = faulty
    o = out[ENCODER_JUMP]  # the record holding the seat's flagged sample of the jump
    assert o is not None and "seat_unusable" in fusion.flag_names(o["status"]) and "com_velocity" not in o
    assert "com_velocity" in (out[ENCODER_JUMP - 10] or {})
