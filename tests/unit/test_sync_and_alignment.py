"""SYNC-counter bookkeeping and per-SYNC alignment: lost or late data is marked, never shifted."""

from __future__ import annotations

import pytest

from orac.gateway.assembler import Assembler, ExpectedNode
from orac.gateway.sync import SyncCounter, sync_frames
from orac.protocol.generated import SEAT
from orac.protocol.tables import PdoLayout
from orac.protocol.wire import pack_values


def test_sync_frames_count_one_to_overflow() -> None:
    frames = sync_frames(240)
    assert [f.data[0] for f in frames] == list(range(1, 241))
    assert all(f.arbitration_id == 0x80 and f.dlc == 1 for f in frames)
    with pytest.raises(ValueError, match=r"outside 2\.\.240"):
        sync_frames(241)


def test_counter_unwraps_across_overflow_without_gaps() -> None:
    c = SyncCounter(overflow=240)
    seqs = [c.observe(((k - 1) % 240) + 1)[0] for k in range(1, 1001)]
    assert seqs == list(range(1, 1001))
    assert c.gaps == 0 and c.missed == 0


def test_counter_detects_lost_syncs() -> None:
    c = SyncCounter(overflow=240)
    for k in (1, 2, 3):
        c.observe(k)
    seq, missed = c.observe(7)
    assert (seq, missed) == (7, 3)
    assert c.gaps == 1 and c.missed == 3
    seq, missed = c.observe(8)
    assert (seq, missed) == (8, 0)


def test_counter_maps_late_pdo_to_its_own_sync() -> None:
    c = SyncCounter(overflow=240)
    for k in range(1, 243):  # wraps: sequence 241 carries counter 1
        c.observe(((k - 1) % 240) + 1)
    assert c.sequence == 242
    assert c.sequence_of(2) == 242
    assert c.sequence_of(1) == 241
    assert c.sequence_of(240) == 240


def _raw(pdo: PdoLayout, values: dict[str, float]) -> bytes:
    """A TPDO's bytes as the node sends them, from physical values."""
    return pack_values(pdo, values, int(values["sync_counter"]))


def _seat_values(counter: int) -> dict[str, float]:
    return {"sync_counter": counter, "status": 0, "position": 0.1, "velocity": 0.0, "acceleration": 0.0}


def test_record_completes_when_every_pdo_arrived() -> None:
    node = ExpectedNode("seat1", 0x20, SEAT)
    asm = Assembler([node])
    tpdo1, tpdo2 = SEAT.tpdos
    assert asm.open(1, 1, 0.0) == []
    assert asm.add(1, node, tpdo1, _raw(tpdo1, _seat_values(1))) is None
    rec = asm.add(1, node, tpdo2, _raw(tpdo2, {"sync_counter": 1, "encoder_counts": 1000}))
    assert rec is not None and rec.complete and rec.samples["seat1"].values["encoder_counts"] == 1000


def test_missing_pdo_marks_record_and_does_not_shift_the_next() -> None:
    node = ExpectedNode("seat1", 0x20, SEAT)
    asm = Assembler([node], late_after=3)
    tpdo1, tpdo2 = SEAT.tpdos
    asm.open(1, 1, 0.0)
    asm.add(1, node, tpdo1, _raw(tpdo1, _seat_values(1)))  # TPDO2 of SYNC 1 never arrives
    done = []
    for seq in range(2, 6):
        done += asm.open(seq, seq, seq * 0.01)
        asm.add(seq, node, tpdo1, _raw(tpdo1, _seat_values(seq)))
        r = asm.add(seq, node, tpdo2, _raw(tpdo2, {"sync_counter": seq, "encoder_counts": seq}))
        assert r is not None and r.sequence == seq and r.complete
    assert [r.sequence for r in done] == [1]
    assert done[0].missing == ["seat1.tpdo2"]


def test_pdo_for_a_closed_sync_is_counted_not_filed_elsewhere() -> None:
    node = ExpectedNode("seat1", 0x20, SEAT)
    asm = Assembler([node])
    assert asm.add(99, node, SEAT.tpdos[0], _raw(SEAT.tpdos[0], _seat_values(99))) is None
    assert asm.orphans == 1


def test_a_thinned_tpdo_is_expected_only_on_its_syncs() -> None:
    node = ExpectedNode("seat1", 0x20, SEAT, {2: 10})
    tpdo1, tpdo2 = SEAT.tpdos
    assert node.expects(tpdo1, 5) and node.expects(tpdo2, 1) and node.expects(tpdo2, 231)
    assert not node.expects(tpdo2, 5) and not node.expects(tpdo2, 240)
    asm = Assembler([node], late_after=3)
    asm.open(1, 5, 0.0)  # counter 5: TPDO 2 not due
    done = asm.add(1, node, tpdo1, _raw(tpdo1, {"sync_counter": 5.0, "status": 0.0}))
    assert done is not None and done.complete
    asm.open(2, 11, 0.01)  # counter 11: due, and it never comes
    asm.add(2, node, tpdo1, _raw(tpdo1, {"sync_counter": 11.0, "status": 0.0}))
    late = [r for s in range(3, 7) for r in asm.open(s, 11 + s, 0.01 * s)]
    assert late[0].sequence == 2 and late[0].missing == ["seat1.tpdo2"]
