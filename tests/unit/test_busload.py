"""Bus load from the protocol tables (protocol/busload.py): frame sizes, and whole crews at 100 Hz."""

from __future__ import annotations

import pytest

from protocol.busload import THINNED_FOR_LARGE_CREWS, bus_load, crew_kinds, frame_bits


def test_frame_bits_classic_can_11_bit() -> None:
    # 47 + 8n bits, and at most (33 + 8n) // 4 stuff bits: the textbook 8-byte frame is 111 bits, 135 worst
    assert frame_bits(8) == 111 and frame_bits(8, worst_case=True) == 135
    assert frame_bits(0) == 47 and frame_bits(0, worst_case=True) == 55
    with pytest.raises(ValueError, match="0 to 8 data bytes"):
        frame_bits(9)


def test_single_is_counted_frame_by_frame() -> None:
    kinds = crew_kinds("1x")
    assert sorted(kinds) == sorted(["boat", "seat", "stretcher", "hr", "oarlock", "oarangle", "oarlock", "oarangle"])
    load = bus_load(kinds, 100.0, heartbeat_ms=100.0)
    # 14 TPDOs and 1 SYNC per sample at 100 Hz, 8 heartbeats at 10 Hz, 1 TIME frame a second
    assert load.frames_per_s == pytest.approx(100 * 15 + 80 + 1)
    assert load.nominal_pct < load.worst_pct < 20.0


def test_an_eight_at_100_hz_is_reported_against_the_design_goal() -> None:
    load = bus_load(crew_kinds("8+"), 100.0)
    print(f"\neight at 100 Hz: {load.describe()}")
    # Not yet within DESIGN's 60 %: every node but the boat and heart rate sends two TPDOs per SYNC.
    assert 70.0 < load.nominal_pct < 80.0


def test_thinning_secondary_tpdos_brings_an_eight_to_the_design_goal() -> None:
    kinds = crew_kinds("8+")
    thinned = bus_load(kinds, 100.0, heartbeat_ms=1000.0, every=THINNED_FOR_LARGE_CREWS)
    print(f"\neight at 100 Hz, oarlock and oar attitude TPDO 2 every 10th SYNC, heartbeats 1 s: {thinned.describe()}")
    # 60.4 %: at the goal, not under it; the heart-rate node's TPDO every SYNC (8.9 points for a slow signal)
    # and the seat's raw encoder counts in a TPDO of their own (7 points) are what is left to win
    assert thinned.nominal_pct < 61.0
    per_node = bus_load([("oarlock", {2: 10})] * 8 + [("oarangle", {2: 10})] * 8 + [k for k in kinds if
                        k not in ("oarlock", "oarangle")], 100.0, heartbeat_ms=1000.0)  # fmt: skip
    assert per_node.bits_per_s_nominal == pytest.approx(thinned.bits_per_s_nominal)


def test_bad_configuration_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="unknown node kind 'rudder'"):
        bus_load(["rudder"], 100.0)
    with pytest.raises(ValueError, match="must be positive"):
        bus_load(["seat"], 0.0)
