"""The record (src/orac/gateway/recorder.py) and the wire (src/orac/protocol/wire.py): what SessionReader gives back is
exactly what was published, the raw log reads back through python-can segment by segment, older record
formats still read, and the compact record is several times smaller than the JSON rows it replaces."""

from __future__ import annotations

import bz2
import json
import sqlite3
from pathlib import Path

import can
import numpy as np
import pytest

from orac.gateway.assembler import NodeSample, Record
from orac.gateway.canio import FrameBatch
from orac.gateway.recorder import Recorder, RecordingError, SessionReader, candump_lines, raw_frames
from orac.protocol import wire
from orac.protocol.generated import OARLOCK, SEAT

STREAMS = [wire.StreamSpec("seat1", "seat"), wire.StreamSpec("oarlock1", "oarlock", {2: 10}),
           wire.StreamSpec("motion", None, fields=("velocity", "status")), wire.StreamSpec("notes", None)]


def _records(n: int) -> list[Record]:
    out = []
    for seq in range(1, n + 1):
        c = (seq - 1) % 240 + 1
        r = Record(seq, c, 1000.0 + seq / 100, sync_seen=seq % 11 != 0)
        seat = NodeSample("seat1")
        seat.add(SEAT.tpdos[0], wire.pack_values(SEAT.tpdos[0], {"position": 0.001 * seq, "velocity": 0.5}, c))
        seat.add(SEAT.tpdos[1], wire.pack_values(SEAT.tpdos[1], {"encoder_counts": seq}, c))
        r.samples["seat1"] = seat
        if seq % 7:  # every 7th record the oarlock is absent altogether
            lock = NodeSample("oarlock1")
            lock.add(OARLOCK.tpdos[0], wire.pack_values(OARLOCK.tpdos[0], {"pin_force": 3.5 * seq}, c))
            if (c - 1) % 10 == 0 and seq % 40 != 11:  # its thinned TPDO 2 (never for SYNC 11, 51 ...)
                lock.add(OARLOCK.tpdos[1], wire.pack_values(OARLOCK.tpdos[1], {"bridge_code": 1000 + seq}, c))
            r.samples["oarlock1"] = lock
        if seq % 3:
            r.samples["motion"] = NodeSample("motion", {"velocity": 4.0 + seq / 1000, "status": 0.0})
        if seq % 2:
            r.samples["notes"] = NodeSample("notes", {"text_len": float(seq)})
        out.append(r)
    return out


def _write(directory: Path, records: list[Record], segment_s: float = 600.0) -> list[bytes]:
    recorder = Recorder(directory, "s1", STREAMS, segment_s=segment_s)
    out = [recorder.record(r) for r in records]
    recorder.close()
    return out


def test_reader_returns_exactly_what_was_published(tmp_path: Path) -> None:
    records = _records(700)
    published = _write(tmp_path / "s1", records)
    reader = SessionReader(tmp_path / "s1")
    assert reader.format == 3 and reader.count() == 700 and reader.last_seq() == 700
    assert reader.messages() == published, "the record holds the wire's bytes"
    schema = wire.Schema.from_dict(json.loads(reader.meta()["wire_schema"]))
    for name in ("seat1", "oarlock1", "motion", "notes"):
        expected = [schema.decode(m, "s1")[1][name] for m in published]
        assert list(reader.samples(name)) == expected
    assert [p["seq"] for p in reader.samples("oarlock1", 10, 12)] == [10, 11, 12]
    reader.close()


def test_payloads_say_what_is_missing_and_values_are_exact() -> None:
    schema = wire.Schema(STREAMS)
    msgs = {r.sequence: schema.encode(r.sequence, r.sync_counter, r.sync_time_s, not r.sync_seen, r.samples)
            for r in _records(40)}
    _, p = schema.decode(msgs[1])
    assert p["seat1"]["valid"] and p["seat1"]["values"]["encoder_counts"] == 1
    assert p["seat1"]["values"]["position"] == pytest.approx(0.001, abs=1e-4)
    assert p["oarlock1"]["valid"] and p["oarlock1"]["values"]["bridge_code"] == 1001  # counter 1: TPDO 2 due
    _, p = schema.decode(msgs[2])
    assert p["oarlock1"]["valid"] and "bridge_code" not in p["oarlock1"]["values"]  # counter 2: not due
    _, p = schema.decode(msgs[7])
    assert p["oarlock1"] == {**p["oarlock1"], "valid": False, "missing": ["oarlock1.all"], "values": {}}
    _, p = schema.decode(msgs[11])
    assert p["seat1"]["sync_missed"] and p["motion"]["values"]["velocity"] == pytest.approx(4.011, abs=1e-6)
    assert p["oarlock1"]["missing"] == ["oarlock1.tpdo2"] and not p["oarlock1"]["valid"]  # due and lost
    _, p = schema.decode(msgs[31])
    assert p["oarlock1"]["valid"] and p["oarlock1"]["values"]["bridge_code"] == 1031
    _, p = schema.decode(msgs[3])
    assert not p["motion"]["valid"] and p["motion"]["missing"] == ["motion.all"]
    assert p["notes"]["values"] == {"text_len": 3.0}
    with pytest.raises(wire.WireError, match="bytes"):
        schema.decode(msgs[1][:-3])


def test_schema_from_another_build_is_refused() -> None:
    d = wire.Schema(STREAMS).as_dict()
    d["streams"][0]["pdos"][0]["format"] = "<BBhh"
    with pytest.raises(wire.WireError, match="differ"):
        wire.Schema.from_dict(d)


def test_compact_record_against_json_rows(tmp_path: Path) -> None:
    """The same samples as the JSON rows of the earlier format 1 (a payload per node per SYNC)."""
    records = _records(3000)
    _write(tmp_path / "v3", records)
    schema = wire.Schema(STREAMS)
    rows = sum(len(json.dumps(p)) + 16 for r in records
               for p in schema.decode(schema.encode(r.sequence, r.sync_counter, r.sync_time_s, False, r.samples))[1]
               .values())  # fmt: skip
    v3 = (tmp_path / "v3" / "samples.sqlite").stat().st_size
    print(f"\n3000 SYNCs of 4 streams: record {v3} B, JSON rows {rows} B (x{rows / v3:.1f})")
    assert v3 < rows / 5


def test_older_formats_still_read_and_are_not_appended_to(tmp_path: Path) -> None:
    d = tmp_path / "old"
    d.mkdir()
    db = sqlite3.connect(d / "samples.sqlite")
    db.executescript("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                     "CREATE TABLE samples (node TEXT, seq INTEGER, sync_counter INTEGER, t REAL, valid INTEGER,"
                     " payload TEXT, PRIMARY KEY (node, seq)) WITHOUT ROWID;"
                     "CREATE TABLE syncs (seq INTEGER PRIMARY KEY, sync_counter INTEGER, t REAL);"
                     "CREATE TABLE events (t REAL, kind TEXT, node TEXT, detail TEXT);")
    payload = {"seq": 1, "sync_counter": 1, "t": 1.0, "valid": True, "missing": [], "values": {"x": 1.0},
               "session": "old"}
    db.execute("INSERT INTO meta VALUES ('session', 'old'), ('nodes', '[\"seat1\"]')")
    db.execute("INSERT INTO samples VALUES ('seat1', 1, 1, 1.0, 1, ?)", (json.dumps(payload),))
    db.execute("INSERT INTO syncs VALUES (1, 1, 1.0)")
    db.commit()
    db.close()
    reader = SessionReader(d)
    assert list(reader.samples("seat1")) == [payload] and reader.last_seq() == 1
    reader.close()
    with pytest.raises(RecordingError, match="older record format"):
        Recorder(d, "old", ["seat1"])


def _batch(frames: list[tuple[float, int, bytes]]) -> FrameBatch:
    return FrameBatch.of([can.Message(timestamp=t, arbitration_id=c, data=d, is_extended_id=False)
                          for t, c, d in frames])


def test_candump_lines_match_python_can_writer() -> None:
    frames = [(1700000000.000001, 0x80, b"\x01"), (1700000000.5, 0x1A0, bytes(range(8))),
              (1700000001.25, 0x720, b"\x05"), (1700000002.0, 0x000, b""), (1700000003.999999, 0x7FF, b"\xff" * 3)]
    import io

    out = io.StringIO()
    writer = can.CanutilsLogWriter(out, channel="can0")
    for t, c, d in frames:
        writer.on_message_received(can.Message(timestamp=t, arbitration_id=c, data=d, is_extended_id=False))
    assert candump_lines(_batch(frames), "can0").decode() == out.getvalue()
    assert candump_lines(_batch(frames)).decode() == out.getvalue(), "the channel the frames came on"


def test_raw_log_segments_compress_when_closed_and_read_in_order(tmp_path: Path) -> None:
    rec = Recorder(tmp_path / "s", "s", STREAMS, segment_s=1.0)
    t0 = 1.7e9
    sent = []
    for k in range(350):  # 3.5 s of SYNCs and a frame at 4 s
        frames = [(t0 + k / 100, 0x80, bytes([k % 240 + 1])), (t0 + k / 100 + 1e-4, 0x1A0, bytes(8))]
        rec.frames_batch(_batch(frames))
        sent += frames
        if k % 50 == 0:
            rec.sync()
    rec.frame(can.Message(timestamp=t0 + 4, arbitration_id=0x81, data=b"\x00\x10\x01", is_extended_id=False))
    sent.append((t0 + 4, 0x81, b"\x00\x10\x01"))
    rec.close()
    names = sorted(p.name for p in (tmp_path / "s").glob("raw-*"))
    # a segment closes at the first write (every sync()) a second of bus time after it opened
    assert names == [f"raw-000{i}.log.bz2" for i in range(1, 5)], "every closed segment is compressed"
    got = [(round(m.timestamp, 6), m.arbitration_id, bytes(m.data)) for m in raw_frames(tmp_path / "s")]
    assert got == [(round(t, 6), c, d) for t, c, d in sent]
    with bz2.open(tmp_path / "s" / "raw-0001.log.bz2", "rt") as fh:  # what bzcat | canplayer sees
        assert fh.readline() == "(1700000000.000000) can0 080#01 R\n"


def test_a_crashed_plain_segment_is_repaired_and_compressed_on_restart(tmp_path: Path) -> None:
    d = tmp_path / "s"
    d.mkdir()
    (d / "raw-0001.log").write_bytes(b"(1700000000.000000) can0 080#01\n(1700000000.0100")  # cut mid-line
    rec = Recorder(d, "s", STREAMS)
    rec.frames_batch(_batch([(1700000001.0, 0x80, b"\x02")]))
    rec.close()
    ids = [m.arbitration_id for m in raw_frames(d)]
    assert ids == [0x80, 0x80] and sorted(p.name for p in d.glob("raw-*")) == ["raw-0001.log.bz2", "raw-0002.log.bz2"]


def test_frame_batch_keeps_flags_and_lengths() -> None:
    msgs = [can.Message(timestamp=1.5, arbitration_id=0x123456, is_extended_id=True, data=b"\x01\x02"),
            can.Message(timestamp=2.0, arbitration_id=0x80, is_extended_id=False, data=b"\x07")]
    b = FrameBatch.of(msgs)
    assert b.cob == [0x123456, 0x80] and b.special[0] and not b.special[1]
    assert b.data == [b"\x01\x02", b"\x07"] and b.t == [1.5, 2.0]
    assert b.message(0).is_extended_id and np.all(b.dlc == [2, 1])
