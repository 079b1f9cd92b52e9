"""Local recording: every raw CAN frame and every assembled sample.

A session directory holds ``raw.log`` (candump ``-L`` format, written by
python-can's CanutilsLogWriter: ``canplayer`` and ``can.LogReader`` replay
it), ``samples-<node>.csv`` (one row per SYNC, with validity) and
``session.json`` (what was configured, counted and lost). Files are flushed
at least every ``flush_interval_s`` so a crash loses at most that much.
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path
from typing import IO, Any

import can

from gateway.assembler import ExpectedNode, Record


class Recorder:
    def __init__(self, directory: Path, nodes: list[ExpectedNode], flush_interval_s: float = 1.0) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.directory = directory
        self._raw = can.CanutilsLogWriter(str(directory / "raw.log"), channel="can0")
        self._files: dict[str, IO[str]] = {}
        self._writers: dict[str, Any] = {}
        self._columns: dict[str, list[str]] = {}
        for n in nodes:
            cols = ["sequence", "sync_counter", "sync_time_s", "valid"]
            for p in n.tables.tpdos:
                cols += [f.key for f in p.fields if f.key not in cols]
            fh = (directory / f"samples-{n.name}.csv").open("w", newline="")
            self._files[n.name] = fh
            self._writers[n.name] = csv.writer(fh)
            self._writers[n.name].writerow(cols)
            self._columns[n.name] = cols
        self._flush_interval_s = flush_interval_s
        self._last_flush = time.monotonic()
        self.records = 0

    def frame(self, msg: can.Message) -> None:
        self._raw.on_message_received(msg)

    def record(self, rec: Record) -> None:
        self.records += 1
        for name, writer in self._writers.items():
            s = rec.samples.get(name)
            valid = s is not None and not any(m.startswith(name + ".") for m in rec.missing)
            row: list[object] = [rec.sequence, rec.sync_counter, f"{rec.sync_time_s:.6f}", int(valid)]
            for col in self._columns[name][4:]:
                v = s.values.get(col) if s else None
                row.append("" if v is None else repr(v))
            writer.writerow(row)
        self.maybe_flush()

    def maybe_flush(self) -> None:
        now = time.monotonic()
        if now - self._last_flush >= self._flush_interval_s:
            self.flush()
            self._last_flush = now

    def flush(self) -> None:
        self._raw.file.flush()
        for fh in self._files.values():
            fh.flush()

    def write_summary(self, summary: dict[str, Any]) -> None:
        path = self.directory / "session.json"
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
        tmp.replace(path)

    def close(self) -> None:
        self.flush()
        self._raw.stop()
        for fh in self._files.values():
            fh.close()
