"""The sample store (gateway/recorder.py): what SessionReader gives back is exactly what was published, in
the compact format (2) and the original one (1), and a session first written as 1 stays 1 when appended to."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from gateway import recorder as rec_mod
from gateway.assembler import NodeSample, Record
from gateway.recorder import Recorder, SessionReader

NODES = ["seat1", "oarlock1"]


def _records(n: int) -> list[Record]:
    out = []
    for seq in range(1, n + 1):
        r = Record(seq, (seq - 1) % 240 + 1, 1000.0 + seq / 100)
        r.samples["seat1"] = NodeSample("seat1", {"sync_counter": float(r.sync_counter), "status": 0.0,
                                                  "position": 0.1 * seq, "encoder_counts": float(seq)})
        if seq % 7:  # every 7th record the oarlock is absent altogether
            values = {"sync_counter": float(r.sync_counter), "status": 0.0, "pin_force": 3.5 * seq}
            if seq % 5 == 0:  # and every 5th its second TPDO is late: fewer values, marked missing
                r.missing.append("oarlock1.tpdo2")
            else:
                values["bridge_code"] = 1000.0 + seq
            r.samples["oarlock1"] = NodeSample("oarlock1", values)
        else:
            r.missing.append("oarlock1.tpdo1")
        out.append(r)
    return out


def _write(directory: Path, records: list[Record]) -> dict[str, list[dict[str, object]]]:
    recorder = Recorder(directory, "s1", NODES)
    published: dict[str, list[dict[str, object]]] = {n: [] for n in NODES}
    for r in records:
        for node, payload in recorder.record(r):
            published[node].append(payload)
    recorder.close()
    return published


@pytest.mark.parametrize("fmt", [1, 2])
def test_reader_returns_exactly_what_was_published(tmp_path: Path, fmt: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(rec_mod, "PAYLOAD_FORMAT", fmt)
    published = _write(tmp_path / "s1", _records(60))
    reader = SessionReader(tmp_path / "s1")
    assert reader.meta()["payload_format"] == str(fmt)
    for node in NODES:
        assert list(reader.samples(node)) == published[node]
    assert [p["seq"] for p in reader.samples("oarlock1", 10, 12)] == [10, 11, 12]
    reader.close()


def test_compact_format_is_several_times_smaller(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    records = _records(2000)
    monkeypatch.setattr(rec_mod, "PAYLOAD_FORMAT", 1)
    _write(tmp_path / "v1", records)
    monkeypatch.setattr(rec_mod, "PAYLOAD_FORMAT", 2)
    _write(tmp_path / "v2", records)
    v1, v2 = ((tmp_path / d / "samples.sqlite").stat().st_size for d in ("v1", "v2"))
    print(f"\nsamples.sqlite for 2000 records of 2 nodes: format 1 {v1} B, format 2 {v2} B (x{v1 / v2:.1f})")
    assert v2 < v1 / 2


def test_a_format_1_session_stays_format_1_when_appended_to(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(rec_mod, "PAYLOAD_FORMAT", 1)
    records = _records(20)
    first = _write(tmp_path / "s1", records[:10])
    db = sqlite3.connect(tmp_path / "s1" / "samples.sqlite")  # as recorded before formats had a name
    db.execute("DELETE FROM meta WHERE key = 'payload_format'")
    db.commit()
    db.close()
    monkeypatch.setattr(rec_mod, "PAYLOAD_FORMAT", 2)
    second = _write(tmp_path / "s1", records[10:])  # the gateway restarted into the same session
    reader = SessionReader(tmp_path / "s1")
    assert reader.meta()["payload_format"] == "1"
    for node in NODES:
        assert list(reader.samples(node)) == first[node] + second[node]
