"""A whole outing without loss: missed SYNCs keep their records, shore's catch-up asks once per range and
finishes, and nothing shore keeps per stream grows with the session."""

from __future__ import annotations

import socket
import threading
import time
from pathlib import Path
from typing import Any

import can
import pytest
import zenoh

from orac.gateway.assembler import ExpectedNode, NodeSample, Record
from orac.gateway.pipeline import Pipeline
from orac.gateway.publisher import BoatLink, recorded_history
from orac.gateway.recorder import Recorder, SessionReader
from orac.protocol.generated import SEAT
from orac.protocol.zenoh_link import peer_config
from orac.shore.subscriber import LatencyHistogram, NodeProgress, ShoreSubscriber, load_samples


def _sync(counter: int, t: float) -> can.Message:
    return can.Message(timestamp=t, arbitration_id=0x80, data=[counter], is_extended_id=False)


def _seat_frames(counter: int, t: float) -> list[can.Message]:
    tpdo1, tpdo2 = SEAT.tpdos
    return [can.Message(timestamp=t, arbitration_id=tpdo1.cob_id(0x20), data=bytes([counter]) + bytes(7),
                        is_extended_id=False),
            can.Message(timestamp=t, arbitration_id=tpdo2.cob_id(0x20), data=bytes([counter]) + bytes(4),
                        is_extended_id=False)]


def test_a_missed_sync_keeps_its_record_and_late_pdos_fill_it() -> None:
    pipe = Pipeline([ExpectedNode("seat1", 0x20, SEAT)], late_after=5)
    out: list[Record] = []
    for c in (1, 2):
        out += pipe.feed(_sync(c, 0.01 * c))
        for f in _seat_frames(c, 0.01 * c):
            out += pipe.feed(f)
    out += pipe.feed(_sync(5, 0.05))  # the gateway lost the SYNCs with counters 3 and 4
    for f in _seat_frames(3, 0.05):  # the node saw SYNC 3 and answered it
        out += pipe.feed(f)
    for f in _seat_frames(5, 0.05):
        out += pipe.feed(f)
    out += pipe.finish()
    by_seq = {r.sequence: r for r in out}
    assert sorted(by_seq) == [1, 2, 3, 4, 5], "every sequence number gets a record"
    assert not by_seq[3].sync_seen and not by_seq[4].sync_seen and by_seq[5].sync_seen
    assert by_seq[3].complete, "the PDOs of a SYNC the gateway missed still land in its record"
    assert by_seq[4].missing == ["seat1.tpdo1", "seat1.tpdo2"]
    assert by_seq[3].sync_time_s == pytest.approx(0.03) and by_seq[4].sync_time_s == pytest.approx(0.04)
    assert pipe.counters.placeholder_records == 2 and pipe.counters.syncs_missed == 2


def test_placeholder_is_recorded_and_read_back_flagged(tmp_path: Path) -> None:
    rec = Recorder(tmp_path / "s", "s", ["seat1"])
    rec.record(Record(7, 7, 0.07, sync_seen=False))
    rec.close()
    reader = SessionReader(tmp_path / "s")
    (row,) = list(reader.samples("seat1"))
    assert row["seq"] == 7 and row["sync_missed"] and not row["valid"] and row["missing"] == ["seat1.all"]


def test_node_progress_keeps_nothing_per_sample_when_in_order() -> None:
    p = NodeProgress()
    for s in range(1, 100_001):
        assert p.add(s)
    assert p.done_upto == 100_000 and not p.above and p.stored == 100_000
    assert not p.add(5), "a duplicate is refused"


def test_node_progress_gaps_and_absent_ranges() -> None:
    p = NodeProgress()
    for s in [*range(1, 11), *range(21, 31), 35]:
        p.add(s)
    assert p.gaps(40) == [(11, 20), (31, 34), (36, 40)]
    assert p.mark_absent(11, 15) == 5, "answered by the boat and not there"
    assert p.gaps(40) == [(16, 20), (31, 34), (36, 40)], "an answered range is never asked again"
    for s in range(16, 21):
        p.add(s)
    assert p.done_upto == 30 and p.above == {35}
    assert p.missing(40) == [(11, 15), (31, 34), (36, 40)]


def test_latency_histogram_quantiles() -> None:
    h = LatencyHistogram()
    for i in range(1, 1001):
        h.add(i * 1e-4)  # 0.1 .. 100 ms
    s = h.summary()
    assert s["median"] == pytest.approx(50.0, abs=0.2) and s["p99"] == pytest.approx(99.0, abs=0.2)
    assert s["max"] == pytest.approx(100.0) and s["samples"] == 1000


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _record(rec: Recorder, link: BoatLink | None, seq: int) -> None:
    r = Record(seq, (seq - 1) % 240 + 1, 1.7e9 + seq / 100)
    r.samples["seat1"] = NodeSample("seat1", {"position": 0.001 * seq}, {1, 2})
    message = rec.record(r)
    if link is not None:
        link.publish(message)


class _Counting:
    """The boat's history, counting what it is asked."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.asked: list[tuple[str, int, int]] = []

    def __call__(self, session: str, first: int, last: int) -> Any:
        self.asked.append(("sync", first, last))
        return self.inner(session, first, last)

    def recorded_upto(self, session: str) -> int:
        return int(self.inner.recorded_upto(session))

    def schema(self, session: str) -> str | None:
        text: str | None = self.inner.schema(session)
        return text


def test_shore_catches_up_once_per_range_ignores_its_acks_and_finishes(tmp_path: Path) -> None:
    port = _free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    boat_dir = tmp_path / "boat"
    with zenoh.open(peer_config(listen=[endpoint])) as zb, zenoh.open(peer_config(connect=[endpoint])) as zs:
        history = _Counting(recorded_history(boat_dir))
        link = BoatLink(zb, "b1", ["seat1", "motion"], history)
        shore = ShoreSubscriber(zs, "b1", tmp_path / "shore", fetch_interval_s=0.2, in_flight_margin=5)
        result: dict[str, Any] = {}

        def run_shore() -> None:
            try:
                result["summary"] = shore.run(timeout_s=3.0, progress=False)
            except BaseException as exc:  # reported by the test, not lost with the thread
                result["error"] = exc

        thread = threading.Thread(target=run_shore)
        thread.start()
        assert link.wait_for_subscribers(10)
        rec = Recorder(boat_dir / "session-1", "session-1", ["seat1", "motion"])
        link.event("start", session="session-1", nodes=["seat1", "motion"], schema=rec.schema.as_dict())
        n = 400
        for seq in range(1, n + 1):
            _record(rec, None if 100 <= seq < 200 else link, seq)  # a radio cut: 100..199 never went out
            if seq % 50 == 0:
                rec.sync()
                time.sleep(0.05)
        rec.close()
        t_end = time.monotonic()
        link.event("end", syncs_seen=n)
        thread.join(timeout=30)
        assert not thread.is_alive(), "shore finishes once the session ended and everything is in"
        assert "error" not in result
        summary = result["summary"]
        finished_s = time.monotonic() - t_end
        link.close()
    assert summary.ended and summary.complete
    assert summary.received == {"seat1": n, "motion": n}
    assert summary.fetched["seat1"] == 100 and summary.live["seat1"] == 300
    # each range was asked for once: the queries never overlap
    seen: set[tuple[str, int]] = set()
    for node, first, last in history.asked:
        span = {(node, s) for s in range(first, last + 1)}
        assert not span & seen, f"range {first}-{last} asked again"
        seen |= span
    assert summary.history_queries <= 4, "one query per round for every stream"
    assert finished_s < 5.0, "shore does not wait out its silence timeout after the end"
    stored = [r["seq"] for r in load_samples(tmp_path / "shore", "seat1")]  # the shore store (src/orac/shore/store.py)
    assert sorted(stored) == list(range(1, n + 1))


def test_shore_settles_what_the_boat_does_not_hold(tmp_path: Path) -> None:
    """Asked for and not in the record: reported missing, never asked again, and shore still finishes."""
    port = _free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    with zenoh.open(peer_config(listen=[endpoint])) as zb, zenoh.open(peer_config(connect=[endpoint])) as zs:
        history = _Counting(recorded_history(tmp_path / "boat"))
        link = BoatLink(zb, "b2", ["seat1"], history)
        shore = ShoreSubscriber(zs, "b2", tmp_path / "shore", fetch_interval_s=0.2)
        assert link.wait_for_subscribers(10)
        rec = Recorder(tmp_path / "boat" / "s", "s", ["seat1"])
        link.event("start", session="s", nodes=["seat1"], schema=rec.schema.as_dict())
        for seq in range(1, 51):
            _record(rec, link, seq)
        rec.close()
        link.event("end", syncs_seen=60)  # the boat claims 60, its record holds 50
        summary = shore.run(timeout_s=5.0, progress=False)
        link.close()
    assert summary.ended and not summary.complete
    assert summary.settled, "what the boat lacks too is settled: shore may seal the session"
    assert summary.missing["seat1"] == list(range(51, 61)) and summary.absent_at_boat["seat1"] == 10
    assert len(history.asked) == 1
