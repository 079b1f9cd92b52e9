"""The shore station's subscriber: receive a boat's samples and store them.

It subscribes to ``orac/<boat>/**``, appends each sample as one JSON line to
``<node>.jsonl`` in its directory, and follows the session events: after
``end`` it knows how many samples each node should have and reports
exactly which sequence numbers it lacks.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import zenoh


@dataclass
class ShoreSummary:
    boat: str
    samples_expected: int | None = None
    received: dict[str, int] = field(default_factory=dict)
    missing: dict[str, list[int]] = field(default_factory=dict)
    duplicates: int = 0
    out_of_order: int = 0
    ended: bool = False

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
    def __init__(self, session: zenoh.Session, boat: str, directory: Path) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.directory = directory
        self.summary = ShoreSummary(boat)
        self._files: dict[str, IO[str]] = {}
        self._seen: dict[str, set[int]] = {}
        self._last: dict[str, int] = {}
        self._prefix = f"orac/{boat}/"
        self._sub = session.declare_subscriber(f"orac/{boat}/**", zenoh.handlers.FifoChannel(1 << 16))

    def _file(self, node: str) -> IO[str]:
        fh = self._files.get(node)
        if fh is None:
            fh = (self.directory / f"{node}.jsonl").open("a")
            self._files[node] = fh
        return fh

    def handle(self, key: str, payload: bytes) -> None:
        rel = key[len(self._prefix):]
        data: dict[str, Any] = json.loads(payload)
        if rel.startswith("sample/"):
            node = rel.split("/", 1)[1]
            seq = int(data["seq"])
            seen = self._seen.setdefault(node, set())
            if seq in seen:
                self.summary.duplicates += 1
                return
            if seq < self._last.get(node, 0):
                self.summary.out_of_order += 1
            self._last[node] = max(seq, self._last.get(node, 0))
            seen.add(seq)
            self._file(node).write(payload.decode() + "\n")
        elif rel == "session":
            if data.get("event") == "start":
                self.summary.samples_expected = int(data["samples_expected"])
                for node in data.get("nodes", []):
                    self._seen.setdefault(node, set())
            elif data.get("event") == "end":
                self.summary.ended = True
                self.summary.samples_expected = int(data["samples_expected"])
            with (self.directory / "session-events.jsonl").open("a") as fh:
                fh.write(payload.decode() + "\n")

    def run(self, timeout_s: float, progress: bool = True) -> ShoreSummary:
        """Receive until the session has ended and everything is in, or ``timeout_s`` of silence."""
        last_rx = time.monotonic()
        last_report = last_rx
        while True:
            sample = self._sub.try_recv()
            now = time.monotonic()
            if sample is None:
                if self.summary.ended and self._have_all():
                    break
                if now - last_rx > timeout_s:
                    break
                time.sleep(0.005)
                continue
            last_rx = now
            self.handle(str(sample.key_expr), sample.payload.to_bytes())
            if progress and now - last_report >= 1.0:
                last_report = now
                got = sum(len(s) for s in self._seen.values())
                print(f"shore: {got} samples received", file=sys.stderr, flush=True)
        self._finish()
        return self.summary

    def _have_all(self) -> bool:
        n = self.summary.samples_expected or 0
        return all(len(s) >= n for s in self._seen.values())

    def _finish(self) -> None:
        n = self.summary.samples_expected or 0
        for node, seen in self._seen.items():
            self.summary.received[node] = len(seen)
            self.summary.missing[node] = [s for s in range(1, n + 1) if s not in seen]
        for fh in self._files.values():
            fh.close()
        self._sub.undeclare()
        summary = {
            "boat": self.summary.boat,
            "samples_expected": self.summary.samples_expected,
            "received": self.summary.received,
            "missing": {k: _ranges(v) for k, v in self.summary.missing.items()},
            "duplicates": self.summary.duplicates,
            "out_of_order": self.summary.out_of_order,
            "ended": self.summary.ended,
        }
        (self.directory / "shore-summary.json").write_text(json.dumps(summary, indent=2) + "\n")


def load_samples(directory: Path, node: str) -> list[dict[str, Any]]:
    """The samples shore stored for ``node``, in sequence order."""
    with (directory / f"{node}.jsonl").open() as fh:
        rows = [json.loads(line) for line in fh if line.strip()]
    return sorted(rows, key=lambda r: int(r["seq"]))
