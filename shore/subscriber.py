"""The shore station's subscriber: receive a boat's samples, store them, and fetch what it lacks.

Live samples arrive on ``orac/<boat>/sample/*`` (protocol/zenoh_keys.py).
Every sample carries its SYNC sequence number, so a gap is a fact, not a
guess: once a second the subscriber asks the boat's history queryable for
every range it lacks below the newest sequence it has seen (and, after the
session's ``end`` event, up to the last one), and publishes its progress on
``orac/<boat>/ack/<shore>`` so the boat can show its backlog.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import zenoh

from protocol import zenoh_keys as keys


@dataclass
class NodeProgress:
    seen: set[int] = field(default_factory=set)
    contiguous: int = 0  # every sequence 1..contiguous is stored
    newest: int = 0
    live: int = 0
    fetched: int = 0

    def add(self, seq: int) -> bool:
        if seq in self.seen:
            return False
        self.seen.add(seq)
        self.newest = max(self.newest, seq)
        while self.contiguous + 1 in self.seen:
            self.contiguous += 1
        return True

    def gaps(self, upto: int) -> list[tuple[int, int]]:
        """Missing ranges (inclusive) in contiguous+1..upto."""
        out: list[tuple[int, int]] = []
        start: int | None = None
        for s in range(self.contiguous + 1, upto + 1):
            if s not in self.seen:
                if start is None:
                    start = s
            elif start is not None:
                out.append((start, s - 1))
                start = None
        if start is not None:
            out.append((start, upto))
        return out


@dataclass
class ShoreSummary:
    boat: str
    session: str = ""
    samples_expected: int | None = None
    received: dict[str, int] = field(default_factory=dict)
    live: dict[str, int] = field(default_factory=dict)
    fetched: dict[str, int] = field(default_factory=dict)
    missing: dict[str, list[int]] = field(default_factory=dict)
    duplicates: int = 0
    history_queries: int = 0
    ended: bool = False
    first_gap_s: float | None = None
    caught_up_s: float | None = None
    latency_ms: dict[str, float] = field(default_factory=dict)  # SYNC on the boat's bus → live arrival here

    @property
    def complete(self) -> bool:
        return self.ended and all(not m for m in self.missing.values())


def _ranges(seqs: list[int]) -> str:
    if not seqs:
        return "none"
    out = []
    start = prev = seqs[0]
    for s in [*seqs[1:], None]:
        if s is not None and s == prev + 1:
            prev = s
            continue
        out.append(f"{start}" if start == prev else f"{start}-{prev}")
        if s is not None:
            start = prev = s
    return ", ".join(out[:10]) + (" ..." if len(out) > 10 else "")


class ShoreSubscriber:
    def __init__(self, session: zenoh.Session, boat: str, directory: Path, shore_id: str = "shore",
                 fetch_interval_s: float = 1.0, in_flight_margin: int = 20) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.directory = directory
        self.boat = boat
        self.summary = ShoreSummary(boat)
        self._session = session
        self._files: dict[str, IO[str]] = {}
        self.progress: dict[str, NodeProgress] = {}
        self._prefix = keys.boat_prefix(boat) + "/"
        self._sub = session.declare_subscriber(f"{keys.boat_prefix(boat)}/**", zenoh.handlers.FifoChannel(1 << 18))
        self._ack = session.declare_publisher(keys.ack_key(boat, shore_id))
        self._fetch_interval_s = fetch_interval_s
        self._margin = in_flight_margin  # newest samples may still be in flight: do not fetch those yet
        self.status: dict[str, Any] = {}
        self._latencies: list[float] = []  # seconds, live samples (the first 200 000)

    def _file(self, node: str) -> IO[str]:
        fh = self._files.get(node)
        if fh is None:
            fh = (self.directory / f"{node}.jsonl").open("a")
            self._files[node] = fh
        return fh

    def _store(self, node: str, payload: dict[str, Any], raw: str, live: bool) -> None:
        prog = self.progress.setdefault(node, NodeProgress())
        if not self.summary.session and payload.get("session"):
            self.summary.session = str(payload["session"])
        if not prog.add(int(payload["seq"])):
            self.summary.duplicates += 1
            return
        if live:
            prog.live += 1
        else:
            prog.fetched += 1
        self._file(node).write(raw + "\n")

    def handle(self, key: str, data: bytes) -> None:
        rel = key[len(self._prefix):]
        if rel.startswith("sample/"):
            payload = json.loads(data)
            if len(self._latencies) < 200_000 and isinstance(payload.get("t"), (int, float)):
                self._latencies.append(time.time() - float(payload["t"]))
            self._store(rel.split("/", 1)[1], payload, data.decode(), live=True)
        elif rel == "session":
            ev = json.loads(data)
            if ev.get("event") == "start":
                self.summary.session = str(ev.get("session", ""))
                if ev.get("samples_expected"):
                    self.summary.samples_expected = int(ev["samples_expected"])
                for node in ev.get("nodes", []):
                    self.progress.setdefault(node, NodeProgress())
            elif ev.get("event") == "end":
                self.summary.ended = True
                self.summary.samples_expected = int(ev.get("syncs_seen") or ev.get("samples_expected") or 0)
            with (self.directory / "session-events.jsonl").open("a") as fh:
                fh.write(data.decode() + "\n")
        elif rel == "status":
            self.status = json.loads(data)

    def fetch_missing(self) -> int:
        """Ask the boat's record for every range this shore lacks; return samples fetched."""
        got = 0
        final = self.summary.ended
        for node, prog in self.progress.items():
            upto = (self.summary.samples_expected or prog.newest) if final else prog.newest - self._margin
            for first, last in prog.gaps(upto):
                if self.summary.first_gap_s is None:
                    self.summary.first_gap_s = time.monotonic()
                got += self._fetch(node, first, last)
        return got

    def _fetch(self, node: str, first: int, last: int) -> int:
        self.summary.history_queries += 1
        selector = f"{keys.history_key(self.boat, node)}?session={self.summary.session};from={first};to={last}"
        got = 0
        # every reply carries a different batch under the same key: no consolidation
        for reply in self._session.get(selector, timeout=10.0, consolidation=zenoh.ConsolidationMode.NONE):
            if reply.ok is None:
                reason = reply.err.payload.to_string() if reply.err is not None else "no reply"
                print(f"shore: history query {selector} failed: {reason}", file=sys.stderr)
                continue
            batch = json.loads(reply.ok.payload.to_bytes())
            for payload in batch.get("samples", []):
                self._store(node, payload, json.dumps(payload, separators=(",", ":")), live=False)
                got += 1
        return got

    def acknowledge(self) -> None:
        self._ack.put(json.dumps({"contiguous": {n: p.contiguous for n, p in self.progress.items()}}))

    def run(self, timeout_s: float, progress: bool = True, until_complete: bool = True) -> ShoreSummary:
        """Receive (and catch up) until the session ended and everything is in, or ``timeout_s`` of silence."""
        last_rx = last_fetch = last_report = time.monotonic()
        while True:
            drained = 0
            while drained < 5000:  # bounded, so fetching and acknowledging never starve under load
                sample = self._sub.try_recv()
                if sample is None:
                    break
                self.handle(str(sample.key_expr), sample.payload.to_bytes())
                drained += 1
            now = time.monotonic()
            if drained:
                last_rx = now
            ended = self.summary.ended
            if now - last_fetch >= self._fetch_interval_s or (ended and self._missing_now() > 0 and not drained):
                last_fetch = now
                if self.fetch_missing():
                    last_rx = time.monotonic()
                    if self._missing_now() == 0 and self.summary.first_gap_s is not None:
                        self.summary.caught_up_s = time.monotonic() - self.summary.first_gap_s
                self.acknowledge()
            if until_complete and ended and self._missing_now() == 0:
                break
            if now - last_rx > timeout_s:
                break
            if progress and now - last_report >= 1.0:
                last_report = now
                got = sum(len(p.seen) for p in self.progress.values())
                print(f"shore: {got} samples stored, {self._behind()} behind the newest", file=sys.stderr, flush=True)
            if not drained:
                time.sleep(0.005)
        self._finish()
        return self.summary

    def _missing_now(self) -> int:
        """Samples still missing of a session whose length is known (0 while it is not)."""
        n = self.summary.samples_expected or 0
        return sum(max(0, n - len(p.seen)) for p in self.progress.values())

    def _behind(self) -> int:
        newest = max((p.newest for p in self.progress.values()), default=0)
        return sum(max(0, newest - len(p.seen)) for p in self.progress.values())

    def _finish(self) -> None:
        n = self.summary.samples_expected or 0
        for node, p in self.progress.items():
            self.summary.received[node] = len(p.seen)
            self.summary.live[node] = p.live
            self.summary.fetched[node] = p.fetched
            self.summary.missing[node] = [s for s in range(1, n + 1) if s not in p.seen]
        if self._latencies:
            lat = sorted(self._latencies)
            self.summary.latency_ms = {"median": round(1e3 * lat[len(lat) // 2], 3),
                                       "p99": round(1e3 * lat[min(len(lat) - 1, int(0.99 * len(lat)))], 3),
                                       "max": round(1e3 * lat[-1], 3), "samples": len(lat)}
        for fh in self._files.values():
            fh.close()
        self.acknowledge()
        self._sub.undeclare()
        self._ack.undeclare()
        summary = {
            "boat": self.summary.boat,
            "session": self.summary.session,
            "samples_expected": self.summary.samples_expected,
            "received": self.summary.received,
            "live": self.summary.live,
            "fetched": self.summary.fetched,
            "missing": {k: _ranges(v) for k, v in self.summary.missing.items()},
            "duplicates": self.summary.duplicates,
            "history_queries": self.summary.history_queries,
            "caught_up_s": self.summary.caught_up_s,
            "latency_ms": self.summary.latency_ms,
            "ended": self.summary.ended,
        }
        (self.directory / "shore-summary.json").write_text(json.dumps(summary, indent=2) + "\n")


def load_samples(directory: Path, node: str) -> list[dict[str, Any]]:
    """The samples shore stored for ``node``, in sequence order."""
    with (directory / f"{node}.jsonl").open() as fh:
        rows = [json.loads(line) for line in fh if line.strip()]
    return sorted(rows, key=lambda r: int(r["seq"]))
