"""Crash-safe local recording: every raw CAN frame and every assembled sample.

A session directory holds:

``raw.log``
    every frame, in candump ``-L`` format (python-can's CanutilsLogWriter;
    ``canplayer`` and ``can.LogReader`` replay it). Flushed and fsync'ed
    every ``sync_interval_s``; after a crash, :func:`repair_raw_log` cuts a
    partial last line so every reader accepts the file.
``samples.sqlite``
    SQLite in WAL mode (embedded, no server): one row per node per SYNC
    (``samples``), the SYNC→time map (``syncs``), supervision ``events``
    and ``meta``. Committed every ``sync_interval_s``; SQLite's journal
    keeps the file consistent through ``kill -9`` or power loss.
``session.json``
    the summary, written (atomically) when the session ends.

So a crash loses at most ``sync_interval_s`` of data (default 0.5 s).
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import can

from gateway.assembler import Record
from gateway.pipeline import Event

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS samples (
    node TEXT NOT NULL, seq INTEGER NOT NULL, sync_counter INTEGER NOT NULL, t REAL NOT NULL,
    valid INTEGER NOT NULL, payload TEXT NOT NULL, PRIMARY KEY (node, seq)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS syncs (seq INTEGER PRIMARY KEY, sync_counter INTEGER NOT NULL, t REAL NOT NULL);
CREATE TABLE IF NOT EXISTS events (t REAL NOT NULL, kind TEXT NOT NULL, node TEXT NOT NULL, detail TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS keysets (id INTEGER PRIMARY KEY, node TEXT NOT NULL, keys TEXT NOT NULL);
"""
# How ``samples.payload`` is written (meta ``payload_format``). 1: the whole published payload as JSON (~275
# bytes a row). 2: only what the row's columns do not hold: ``[keyset, [values...]]`` or ``[keyset, [values...],
# [missing...]]``, the value names once per node in ``keysets`` and the session in ``meta`` (~4x smaller).
# SessionReader gives the same payload for both; a session first written as 1 stays 1 when appended to.
PAYLOAD_FORMAT = 2


def sample_payload(rec: Record, node: str, session: str) -> dict[str, Any]:
    """The payload of one node's sample: recorded, published and served from history alike."""
    s = rec.samples.get(node)
    missing = [m for m in rec.missing if m.startswith(node + ".")]
    payload = {
        "seq": rec.sequence,
        "sync_counter": rec.sync_counter,
        "t": rec.sync_time_s,
        "valid": s is not None and not missing,
        "missing": missing if s is not None else [f"{node}.all"],
        "values": s.values if s else {},
        "session": session,
    }
    if not rec.sync_seen:
        payload["sync_missed"] = True  # the gateway did not see this SYNC: ``t`` is interpolated
    return payload


def repair_raw_log(path: Path) -> int:
    """Cut a partial last line (left by a crash mid-write); return the bytes removed."""
    if not path.exists():
        return 0
    size = path.stat().st_size
    if size == 0:
        return 0
    with path.open("rb+") as fh:
        back = min(size, 4096)
        fh.seek(size - back)
        tail = fh.read(back)
        if tail.endswith(b"\n"):
            return 0
        cut = tail.rfind(b"\n")
        keep = size - back + cut + 1 if cut >= 0 else 0
        fh.truncate(keep)
        return size - keep


class Recorder:
    def __init__(self, directory: Path, session: str, nodes: list[str], sync_interval_s: float = 0.5,
                 meta: dict[str, Any] | None = None) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.directory = directory
        self.session = session
        self.nodes = nodes
        repair_raw_log(directory / "raw.log")
        self._raw = can.CanutilsLogWriter(str(directory / "raw.log"), channel="can0", append=True)
        self._db = sqlite3.connect(directory / "samples.sqlite", isolation_level=None, check_same_thread=False)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.executescript(SCHEMA)
        self._db.execute("BEGIN")
        fmt = self._db.execute("SELECT value FROM meta WHERE key = 'payload_format'").fetchone()
        has_rows = self._db.execute("SELECT 1 FROM samples LIMIT 1").fetchone() is not None
        self._format = int(fmt[0]) if fmt else (1 if has_rows else PAYLOAD_FORMAT)
        self._keysets: dict[tuple[str, tuple[str, ...]], int] = {
            (node, tuple(json.loads(keys))): kid for kid, node, keys in self._db.execute("SELECT * FROM keysets")
        }
        base = {"session": session, "nodes": json.dumps(nodes), "started": str(time.time()),
                "payload_format": str(self._format)}  # fmt: skip
        for k, v in {**base, **{k: json.dumps(v) for k, v in (meta or {}).items()}}.items():
            self._db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (k, v))
        self._db.execute("DELETE FROM meta WHERE key = 'closed'")  # appended to again: open until closed
        self._sync_interval_s = sync_interval_s
        self._last_sync = time.monotonic()
        self.records = 0
        self.frames = 0

    def frame(self, msg: can.Message) -> None:
        self._raw.on_message_received(msg)
        self.frames += 1

    def record(self, rec: Record) -> list[tuple[str, dict[str, Any]]]:
        """Store one record; return (node, payload) pairs for publishing."""
        self.records += 1
        self._db.execute("INSERT OR REPLACE INTO syncs VALUES (?, ?, ?)",
                         (rec.sequence, rec.sync_counter, rec.sync_time_s))
        out = []
        for node in self.nodes:
            payload = sample_payload(rec, node, self.session)
            stored = payload if self._format == 1 else self._compact(node, payload)
            self._db.execute("INSERT OR REPLACE INTO samples VALUES (?, ?, ?, ?, ?, ?)",
                             (node, rec.sequence, rec.sync_counter, rec.sync_time_s, int(payload["valid"]),
                              json.dumps(stored, separators=(",", ":"))))
            out.append((node, payload))
        return out

    def _compact(self, node: str, payload: dict[str, Any]) -> list[Any]:
        values: dict[str, Any] = payload["values"]
        keys = tuple(values)
        kid = self._keysets.get((node, keys))
        if kid is None:
            kid = len(self._keysets) + 1
            self._db.execute("INSERT INTO keysets VALUES (?, ?, ?)", (kid, node, json.dumps(list(keys))))
            self._keysets[(node, keys)] = kid
        row: list[Any] = [kid, list(values.values())]
        if payload["missing"] or payload.get("sync_missed"):
            row.append(payload["missing"])
        if payload.get("sync_missed"):
            row.append(1)
        return row

    def event(self, ev: Event) -> None:
        self._db.execute("INSERT INTO events VALUES (?, ?, ?, ?)", (ev.t, ev.kind, ev.node, ev.detail))

    def maybe_sync(self) -> None:
        now = time.monotonic()
        if now - self._last_sync >= self._sync_interval_s:
            self.sync()
            self._last_sync = now

    def sync(self) -> None:
        """Make everything so far durable."""
        self._raw.file.flush()
        os.fsync(self._raw.file.fileno())
        self._db.execute("COMMIT")
        self._db.execute("BEGIN")

    def write_summary(self, summary: dict[str, Any]) -> None:
        self._db.execute("INSERT OR REPLACE INTO meta VALUES ('summary', ?)", (json.dumps(summary),))
        path = self.directory / "session.json"
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
        tmp.replace(path)

    def close(self) -> None:
        # the record is final: history can say that whatever it lacks now it will never hold
        self._db.execute("INSERT OR REPLACE INTO meta VALUES ('closed', ?)", (str(time.time()),))
        self.sync()
        self._db.execute("COMMIT")
        self._db.close()
        self._raw.stop()


class SessionReader:
    """Read a recorded session (also while it is being written: WAL allows it)."""

    def __init__(self, directory: Path) -> None:
        if not (directory / "samples.sqlite").exists():
            raise FileNotFoundError(f"{directory} holds no recorded session (no samples.sqlite)")
        self.directory = directory
        uri = f"file:{directory / 'samples.sqlite'}?mode=ro"
        self._db = sqlite3.connect(uri, uri=True, check_same_thread=False)

    def meta(self) -> dict[str, str]:
        return dict(self._db.execute("SELECT key, value FROM meta").fetchall())

    @property
    def session(self) -> str:
        return self.meta().get("session", self.directory.name)

    @property
    def nodes(self) -> list[str]:
        return list(json.loads(self.meta().get("nodes", "[]")))

    def samples(self, node: str, first: int = 1, last: int | None = None) -> Iterator[dict[str, Any]]:
        """The node's samples, seq first..last, each the payload that was published (either format)."""
        hi = last if last is not None else 1 << 62
        meta = self.meta()
        compact = int(meta.get("payload_format", "1")) >= 2
        session = meta.get("session", self.directory.name)
        keysets: dict[int, list[str]] = {}
        rows = self._db.execute(
            "SELECT seq, sync_counter, t, valid, payload FROM samples WHERE node = ? AND seq BETWEEN ? AND ? "
            "ORDER BY seq", (node, first, hi)
        )  # fmt: skip
        for seq, counter, t, valid, payload in rows:
            if not compact:
                yield json.loads(payload)
                continue
            row = json.loads(payload)
            kid = int(row[0])
            if kid not in keysets:  # new ones appear while a session is being written: look again
                keysets.update((int(i), json.loads(k)) for i, k in self._db.execute("SELECT id, keys FROM keysets"))
            out = {"seq": seq, "sync_counter": counter, "t": t, "valid": bool(valid),
                   "missing": row[2] if len(row) > 2 else [], "values": dict(zip(keysets[kid], row[1], strict=True)),
                   "session": session}  # fmt: skip
            if len(row) > 3 and row[3]:
                out["sync_missed"] = True
            yield out

    def count(self, node: str | None = None) -> int:
        if node is None:
            return int(self._db.execute("SELECT COUNT(*) FROM syncs").fetchone()[0])
        return int(self._db.execute("SELECT COUNT(*) FROM samples WHERE node = ?", (node,)).fetchone()[0])

    def last_seq(self) -> int:
        v = self._db.execute("SELECT MAX(seq) FROM syncs").fetchone()[0]
        return int(v or 0)

    def events(self) -> list[dict[str, Any]]:
        return [{"t": t, "kind": k, "node": n, "detail": d}
                for t, k, n, d in self._db.execute("SELECT t, kind, node, detail FROM events ORDER BY t")]

    def close(self) -> None:
        self._db.close()
