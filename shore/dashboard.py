"""``orac dashboard``: a coach's live web dashboard over a shore store (DESIGN §5).

The store is what ``orac shore --out DIR`` writes (shore/subscriber.py): one ``<node>.jsonl`` file per node,
one JSON line per sample (``seq``, ``valid``, ``values``, ...), plus ``session-events.jsonl``. ``--store`` is
either such a directory (one boat, named after the directory) or a directory of them (many boats, one per
subdirectory holding ``.jsonl`` files; new ones are picked up as they appear).

One background reader tails every file by byte offset (only complete lines; a partial last line waits for
its newline; a file that shrinks is read again from the start), keeps each node's values in arrays indexed by
sequence number, and recomputes the strokes (shore/strokes.py) from the earliest sample that changed. A line
that is not a sample is counted and reported per node, never fatal. If the reader itself fails, every API
request answers 500 with its error and the page shows it: the reader cannot die silently.

Endpoints (JSON unless noted; NaN is ``null``):

``/``                            the page (HTML + JavaScript, canvas plots; polls once a second)
``/api/boats``                   the boats in the store, their nodes and completeness
``/api/<boat>/strokes?last=N``   per-stroke table of every oar (the last N strokes; all without ``last``),
                                 and crew synchrony against the stroke seat's oar
``/api/<boat>/latest``           the newest sample of every node, and completeness (stored / expected)
``/api/<boat>/curves?stroke=N``  force-angle curve of every oar and boat speed through stroke N of the
                                 reference oar (negative N counts from the end; default -1, the last)

Signals: oar N's sweep is ``oarangleN.sweep`` (``oarlockN.sweep_angle`` when the boat has no oarangleN), its
force ``oarlockN.pin_force``; samples whose node flags ``sensor_absent`` (or, for the oarlock's sweep,
``sweep_absent``) count as missing. Boat velocity is the ``motion`` stream's ``velocity`` (gateway/fusion.py),
whose record ``seq`` describes SYNC ``seq - lag_samples``: it is shifted back by that lag. Sample times are
``(seq - 1) / rate``, the rate from the session's ``start`` event (``sample_rate_hz``), else ``--rate-hz``.
The reference oar is the highest-numbered one: seats are numbered from the bow, so it is the stroke seat's.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import threading
import time
import traceback
from dataclasses import dataclass, field, replace
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, unquote, urlsplit

import numpy as np
import numpy.typing as npt

from protocol.errors import OracError
from protocol.generated import OARANGLE, OARLOCK
from shore.strokes import DEFAULT_MOMENT_ARM_M, MIN_STROKE_S, Stroke, crew_synchrony, strokes

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

EVENTS_FILE = "session-events.jsonl"
MOTION = "motion"  # gateway/fusion.py STREAM
DEFAULT_RATE_HZ = 100.0
MAX_SEQ = 100_000_000  # 11.5 days at 100 Hz: a larger seq is a corrupt line, not a reason to allocate gigabytes
CHUNK_BYTES = 1 << 20  # read at most this much of one file per pass, so a big backlog never blocks the API long
OAR_NODE = re.compile(r"^(oarangle|oarlock)(\d+)$")


def _bit(flags: dict[int, str], name: str) -> int:
    return next(1 << b for b, n in flags.items() if n == name)


OARANGLE_ABSENT = _bit(OARANGLE.flags["oarangle_status"], "sensor_absent")
OARLOCK_ABSENT = _bit(OARLOCK.flags["oarlock_status"], "sensor_absent")
OARLOCK_SWEEP_ABSENT = _bit(OARLOCK.flags["oarlock_status"], "sweep_absent")


class StoreError(OracError):
    """The store cannot be used (missing directory)."""


class ReaderFailed(Exception):
    """The background reader stopped: its error is the message."""


class NotFound(Exception):
    """404: no such boat, stroke or endpoint."""


class BadRequest(Exception):
    """400: a query parameter that cannot be used."""


def clean(v: Any) -> Any:
    """JSON-ready: NaN and infinities become None, numpy scalars Python numbers, tuples lists."""
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, dict):
        return {str(k): clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [clean(x) for x in v]
    return v


# -- one node's samples -----------------------------------------------------------------------------------------


@dataclass
class NodeSeries:
    """Every value of one node by sequence number (index seq - 1; NaN where there is no sample)."""

    name: str
    capacity: int = 0
    columns: dict[str, FloatArray] = field(default_factory=dict)
    present: BoolArray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    stored: int = 0
    duplicates: int = 0
    newest: int = 0
    latest: dict[str, Any] | None = None

    def _grow(self, need: int) -> None:
        if need <= self.capacity:
            return
        cap = max(need, 2 * self.capacity, 4096)
        for k, col in self.columns.items():
            new = np.full(cap, np.nan)
            new[: self.capacity] = col
            self.columns[k] = new
        present = np.zeros(cap, dtype=bool)
        present[: self.capacity] = self.present
        self.present = present
        self.capacity = cap

    def put(self, seq: int, values: dict[str, float], payload: dict[str, Any]) -> None:
        self._grow(seq)
        i = seq - 1
        if self.present[i]:
            self.duplicates += 1
            for col in self.columns.values():
                col[i] = np.nan
        else:
            self.present[i] = True
            self.stored += 1
        for k, v in values.items():
            if k not in self.columns:
                self.columns[k] = np.full(self.capacity, np.nan)
            self.columns[k][i] = v
        if seq >= self.newest:
            self.newest = seq
            self.latest = payload

    def column(self, key: str, lo: int, hi: int) -> FloatArray:
        """Values of ``key`` for indices lo..hi-1 (NaN outside what is stored)."""
        out = np.full(max(0, hi - lo), np.nan)
        col = self.columns.get(key)
        if col is None:
            return out
        a, b = max(lo, 0), min(hi, self.capacity)
        if b > a:
            out[a - lo: b - lo] = col[a:b]
        return out


# -- tailing a file ---------------------------------------------------------------------------------------------


@dataclass
class Tail:
    """A JSON-lines file read by byte offset, complete lines only."""

    path: Path
    offset: int = 0
    line_no: int = 0
    malformed: int = 0
    errors: list[str] = field(default_factory=list)  # the last 5; replaced, never mutated (API threads read it)
    restarted: int = 0

    def read(self, limit: int = CHUNK_BYTES) -> tuple[list[tuple[int, str]], bool, bool]:
        """(numbered new lines, more pending, restarted from the start because the file shrank)."""
        try:
            size = self.path.stat().st_size
        except FileNotFoundError:
            return [], False, False
        restarted = False
        if size < self.offset:  # truncated or replaced: read it again
            self.offset = self.line_no = 0
            self.restarted += 1
            restarted = True
        if size == self.offset:
            return [], False, restarted
        with self.path.open("rb") as fh:
            fh.seek(self.offset)
            data = fh.read(limit)
        end = data.rfind(b"\n")
        if end < 0:
            if len(data) >= limit:  # one line longer than the chunk: not a sample; skip it whole
                self.offset += len(data)
                self.bad(self.line_no + 1, f"line longer than {limit} bytes")
                return [], True, restarted
            return [], False, restarted  # a partial line: its writer has not finished it
        block = data[: end + 1]
        self.offset += len(block)
        lines = []
        for raw in block.split(b"\n")[:-1]:
            self.line_no += 1
            lines.append((self.line_no, raw.decode("utf-8", errors="replace")))
        return lines, self.offset < size, restarted

    def bad(self, line_no: int, why: str) -> None:
        self.malformed += 1
        self.errors = [*self.errors[-4:], f"{self.path.name}:{line_no}: {why}"]


def parse_sample(text: str) -> tuple[int, dict[str, float], dict[str, Any]]:
    """(seq, numeric values, payload) of one stored line; ValueError says why it is not a sample."""
    try:
        row = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not JSON ({exc.msg} at column {exc.colno})") from None
    if not isinstance(row, dict):
        raise ValueError("not a JSON object")
    seq = row.get("seq")
    if not isinstance(seq, int) or isinstance(seq, bool) or not 1 <= seq <= MAX_SEQ:
        raise ValueError(f"seq {seq!r} is not a sequence number 1..{MAX_SEQ}")
    values = row.get("values", {})
    if not isinstance(values, dict):
        raise ValueError("values is not an object")
    numeric = {str(k): float(v) for k, v in values.items()
               if isinstance(v, (int, float)) and not isinstance(v, bool)}
    return seq, numeric, row


# -- one boat ---------------------------------------------------------------------------------------------------


@dataclass
class OarStrokes:
    oar: int
    sweep_source: str
    force_source: str
    strokes: list[Stroke] = field(default_factory=list)


class BoatStore:
    """One boat's store directory, tailed; its strokes kept up to date."""

    def __init__(self, name: str, directory: Path, rate_hz: float, moment_arm_m: float) -> None:
        self.name = name
        self.directory = directory
        self.default_rate_hz = rate_hz
        self.moment_arm_m = moment_arm_m
        self.nodes: dict[str, NodeSeries] = {}
        self.tails: dict[str, Tail] = {}
        self.events = Tail(directory / EVENTS_FILE)
        self.session = ""
        self.samples_expected: int | None = None
        self.sample_rate_hz: float | None = None
        self.ended = False
        self.oars: dict[str, OarStrokes] = {}
        self.dirty_from: int | None = None  # lowest sample index changed since the strokes were computed
        self.computed_length = 0
        self.stroke_seconds = 0.0  # time spent computing strokes
        self.partial_updates = 0  # oar updates that kept the earlier strokes
        self.full_updates = 0  # oar updates that segmented the whole session again

    @property
    def rate_hz(self) -> float:
        return self.sample_rate_hz or self.default_rate_hz

    def _mark(self, index: int) -> None:
        self.dirty_from = index if self.dirty_from is None else min(self.dirty_from, index)

    def read(self, lock: threading.Lock) -> bool:
        """Read what the files gained; True while some file has more pending."""
        more = False
        files = sorted(p for p in self.directory.glob("*.jsonl") if p.name != EVENTS_FILE)
        for path in files:
            node = path.stem
            tail = self.tails.get(node)
            if tail is None:
                tail = Tail(path)
                with lock:
                    self.tails[node] = tail
            lines, pending, restarted = tail.read()
            more |= pending
            parsed: list[tuple[int, dict[str, float], dict[str, Any]]] = []
            for line_no, text in lines:
                if not text.strip():
                    continue
                try:
                    parsed.append(parse_sample(text))
                except (ValueError, OverflowError, RecursionError) as exc:
                    tail.bad(line_no, str(exc) or type(exc).__name__)
            with lock:
                if restarted or node not in self.nodes:
                    self.nodes[node] = NodeSeries(node)
                    self._mark(0)
                series = self.nodes[node]
                for seq, values, payload in parsed:
                    series.put(seq, values, payload)
                if parsed:
                    self._mark(min(p[0] for p in parsed) - 1)
        lines, pending, _ = self.events.read()
        more |= pending
        for line_no, text in lines:
            if text.strip():
                self._event(line_no, text, lock)
        return more

    def _event(self, line_no: int, text: str, lock: threading.Lock) -> None:
        try:
            ev = json.loads(text)
            if not isinstance(ev, dict):
                raise ValueError("not a JSON object")
            kind = ev.get("event")
            expected = ev.get("syncs_seen") or ev.get("samples_expected") if kind == "end" else ev.get(
                "samples_expected")
            expected = int(expected) if expected else None
            rate = ev.get("sample_rate_hz")
            rate = float(rate) if isinstance(rate, (int, float)) and 0 < rate < 1e6 else None
        except (ValueError, TypeError, OverflowError, RecursionError) as exc:
            self.events.bad(line_no, str(exc))
            return
        with lock:
            if kind == "start":
                self.session = str(ev.get("session", ""))
                self.ended = False
                if expected:
                    self.samples_expected = expected
                if rate is not None and rate != self.sample_rate_hz:
                    self.sample_rate_hz = rate
                    self._mark(0)  # every sample's time changes
            elif kind == "end":
                self.ended = True
                if expected:
                    self.samples_expected = expected

    # -- signals ------------------------------------------------------------------------------------------------

    def length(self) -> int:
        return max((s.newest for s in self.nodes.values()), default=0)

    def oar_numbers(self) -> list[int]:
        found = set()
        for node in self.nodes:
            m = OAR_NODE.match(node)
            if m:
                found.add(int(m.group(2)))
        return sorted(found)

    def sources(self, oar: int) -> tuple[str, str]:
        if f"oarangle{oar}" in self.nodes:
            return f"oarangle{oar}.sweep", f"oarlock{oar}.pin_force"
        return f"oarlock{oar}.sweep_angle", f"oarlock{oar}.pin_force"

    def signals(self, oar: int, lo: int, hi: int) -> tuple[FloatArray, FloatArray]:
        """Sweep (deg) and pin force (N) of ``oar`` for sample indices lo..hi-1, NaN where missing."""
        angle = self.nodes.get(f"oarangle{oar}")
        lock = self.nodes.get(f"oarlock{oar}")
        nan = np.full(max(0, hi - lo), np.nan)
        force = nan.copy()
        if lock is not None:
            status = np.nan_to_num(lock.column("status", lo, hi)).astype(np.int64)
            force = np.where(status & OARLOCK_ABSENT, np.nan, lock.column("pin_force", lo, hi))
        if angle is not None:
            status = np.nan_to_num(angle.column("status", lo, hi)).astype(np.int64)
            sweep = np.where(status & OARANGLE_ABSENT, np.nan, angle.column("sweep", lo, hi))
        elif lock is not None:
            status = np.nan_to_num(lock.column("status", lo, hi)).astype(np.int64)
            sweep = np.where(status & (OARLOCK_ABSENT | OARLOCK_SWEEP_ABSENT), np.nan,
                             lock.column("sweep_angle", lo, hi))
        else:
            sweep = nan
        return sweep, force

    def velocity(self, lo: int, hi: int, key: str = "velocity") -> FloatArray | None:
        motion = self.nodes.get(MOTION)
        if motion is None or key not in motion.columns:
            return None
        lag = int((motion.latest or {}).get("values", {}).get("lag_samples", 0) or 0)
        return motion.column(key, lo + lag, hi + lag)

    def seat_of(self, oar: int) -> int:
        """The seat an oar belongs to: sculling (twice as many oars as seats) oars 2s-1 and 2s, else oar s
        (sim/boats.py oar_layout, the ORAC numbering)."""
        seats = sum(1 for node in self.nodes if node.startswith("seat"))
        oars = len(self.oar_numbers())
        return (oar + 1) // 2 if seats and oars == 2 * seats else oar

    def extras(self, oar: int, lo: int, hi: int) -> dict[str, FloatArray]:
        """The optional stroke inputs this store has for ``oar``'s rower: seat velocity (catch factor), foot
        force, centre-of-mass velocity; NaN where a sample is missing."""
        out: dict[str, FloatArray] = {}
        seat = self.seat_of(oar)
        for name, node, key in (("seat_velocity_m_s", f"seat{seat}", "velocity"),
                                ("foot_force_n", f"stretcher{seat}", "normal_force")):  # fmt: skip
            store = self.nodes.get(node)
            if store is not None and key in store.columns:
                out[name] = store.column(key, lo, hi)
        com = self.velocity(lo, hi, "com_velocity")
        if com is not None:
            out["com_velocity_m_s"] = com
        return out

    def times(self, lo: int, hi: int) -> FloatArray:
        return np.arange(lo, hi, dtype=np.float64) / self.rate_hz

    # -- strokes ------------------------------------------------------------------------------------------------

    def update_strokes(self, lock: threading.Lock) -> None:
        """Recompute each oar's strokes from the earliest changed sample (earlier strokes are kept)."""
        with lock:
            dirty = self.dirty_from
            self.dirty_from = None
            n = self.length()
            numbers = self.oar_numbers()
        if dirty is None:
            return
        started = time.perf_counter()
        guard = math.ceil((MIN_STROKE_S + 0.5) * self.rate_hz)  # a later extreme can still merge with these
        for oar in numbers:
            name = f"oar{oar}"
            with lock:
                prev = self.oars.get(name)
                old = list(prev.strokes) if prev is not None else []
                sweep_src, force_src = self.sources(oar)
                keep = [s for s in old if s.i_next_catch + guard < dirty]
                start = max(0, keep[-1].i_next_catch - 2) if keep else 0
                sweep, force = self.signals(oar, start, n)
                vel = self.velocity(start, n)
                extra = self.extras(oar, start, n)
                t = self.times(start, n)
            new = self._strokes(t, sweep, force, vel, start, extra)
            if keep:
                boundary = keep[-1].i_next_catch
                new = [s for s in new if s.i_catch >= boundary]
                if new and new[0].i_catch != boundary:  # the segmentation moved: do the whole session again
                    with lock:
                        sweep, force = self.signals(oar, 0, n)
                        vel = self.velocity(0, n)
                        extra = self.extras(oar, 0, n)
                        t = self.times(0, n)
                    keep, new = [], self._strokes(t, sweep, force, vel, 0, extra)
            if keep:
                self.partial_updates += 1
            else:
                self.full_updates += 1
            merged = [replace(s, index=i) for i, s in enumerate([*keep, *new])]
            with lock:
                self.oars[name] = OarStrokes(oar, sweep_src, force_src, merged)
        with lock:
            self.computed_length = n
            self.stroke_seconds += time.perf_counter() - started

    def _strokes(self, t: FloatArray, sweep: FloatArray, force: FloatArray, vel: FloatArray | None,
                 start: int, extra: dict[str, FloatArray] | None = None) -> list[Stroke]:
        e = extra or {}
        found = strokes(t, sweep, force, vel, moment_arm_m=self.moment_arm_m,
                        seat_velocity_m_s=e.get("seat_velocity_m_s"), foot_force_n=e.get("foot_force_n"),
                        com_velocity_m_s=e.get("com_velocity_m_s"))  # fmt: skip
        return [replace(s, i_catch=s.i_catch + start, i_finish=s.i_finish + start,
                        i_next_catch=s.i_next_catch + start) for s in found]

    def reference(self) -> str | None:
        return f"oar{max(self.oar_numbers())}" if self.oar_numbers() else None

    # -- answers (call with the lock held) ------------------------------------------------------------------------

    def completeness(self) -> dict[str, Any]:
        newest = self.length()
        expected = self.samples_expected or newest
        nodes = {}
        for name, s in sorted(self.nodes.items()):
            tail = self.tails.get(name)
            nodes[name] = {"stored": s.stored, "expected": expected, "missing": max(0, expected - s.stored),
                           "newest_seq": s.newest, "duplicates": s.duplicates,
                           "malformed": tail.malformed if tail else 0,
                           "malformed_examples": list(tail.errors) if tail else []}
        stored = sum(s.stored for s in self.nodes.values())
        total = expected * len(self.nodes)
        return {"samples_expected": self.samples_expected, "expected_so_far": expected, "ended": self.ended,
                "stored": stored, "expected": total, "fraction": stored / total if total else None,
                "malformed_lines": sum(t.malformed for t in self.tails.values()) + self.events.malformed,
                "session_event_errors": list(self.events.errors), "nodes": nodes}

    def summary(self) -> dict[str, Any]:
        c = self.completeness()
        return {"boat": self.name, "path": str(self.directory), "session": self.session,
                "nodes": sorted(self.nodes), "oars": [f"oar{o}" for o in self.oar_numbers()],
                "newest_seq": self.length(), "sample_rate_hz": self.rate_hz, "samples_expected": c["samples_expected"],
                "stored": c["stored"], "expected": c["expected"], "fraction": c["fraction"],
                "malformed_lines": c["malformed_lines"], "ended": self.ended}

    def strokes_json(self, last: int | None) -> dict[str, Any]:
        ref = self.reference()
        oars = {}
        for number in self.oar_numbers():  # an oar whose strokes are not computed yet has none
            sweep_src, force_src = self.sources(number)
            o = self.oars.get(f"oar{number}") or OarStrokes(number, sweep_src, force_src)
            name = f"oar{number}"
            rows = o.strokes[-last:] if last else o.strokes
            oars[name] = {"sweep": o.sweep_source, "force": o.force_source, "count": len(o.strokes),
                          "strokes": [s.as_dict() for s in rows]}
        sync: list[dict[str, Any]] = []
        if ref is not None and ref in self.oars:
            rows_sync = crew_synchrony({k: v.strokes for k, v in self.oars.items()}, ref)
            sync = [r.as_dict() for r in (rows_sync[-last:] if last else rows_sync)]
        motion = self.nodes.get(MOTION)
        return {"boat": self.name, "reference": ref, "sample_rate_hz": self.rate_hz,
                "moment_arm_m": self.moment_arm_m, "samples_used": self.computed_length,
                "updates": {"partial": self.partial_updates, "full": self.full_updates,
                            "seconds": round(self.stroke_seconds, 4)},
                "boat_velocity": f"{MOTION}.velocity" if motion is not None and "velocity" in motion.columns else None,
                "oars": oars, "synchrony": sync}

    def latest_json(self) -> dict[str, Any]:
        nodes = {}
        for name, s in sorted(self.nodes.items()):
            p = s.latest or {}
            nodes[name] = {"seq": s.newest, "t": p.get("t"), "valid": p.get("valid"), "missing": p.get("missing"),
                           "values": p.get("values", {}), "stored": s.stored}
        return {"boat": self.name, "session": self.session, "newest_seq": self.length(),
                "time_s": (self.length() - 1) / self.rate_hz if self.length() else None,
                "nodes": nodes, "completeness": self.completeness()}

    def curves_json(self, stroke: int) -> dict[str, Any]:
        ref = self.reference()
        ref_strokes = self.oars[ref].strokes if ref is not None and ref in self.oars else []
        base: dict[str, Any] = {"boat": self.name, "reference": ref, "count": len(ref_strokes)}
        if not ref_strokes:
            if stroke < 0:
                return {**base, "stroke": None, "oars": {}, "boat_speed": None}
            raise NotFound(f"boat {self.name!r} has no strokes yet")
        if not -len(ref_strokes) <= stroke < len(ref_strokes):
            raise NotFound(f"stroke {stroke} out of range: boat {self.name!r} has {len(ref_strokes)} strokes")
        r = ref_strokes[stroke]
        oars: dict[str, dict[str, Any]] = {}
        for name, o in sorted(self.oars.items(), key=lambda kv: kv[1].oar):
            match = min(o.strokes, key=lambda s: abs(s.t_catch_s - r.t_catch_s), default=None)
            if match is None or abs(match.t_catch_s - r.t_catch_s) > 0.3:
                oars[name] = {"stroke": None}
                continue
            sweep, force = self.signals(o.oar, match.i_catch, match.i_next_catch + 1)
            oars[name] = {"stroke": match.index, "complete": match.complete, "flags": list(match.flags),
                          "i_finish": match.i_finish - match.i_catch, "angle_deg": sweep.tolist(),
                          "force_n": force.tolist(), "peak_force_n": match.peak_force_n,
                          "catch_angle_deg": match.catch_angle_deg, "finish_angle_deg": match.finish_angle_deg}
        lo, hi = r.i_catch, r.i_next_catch + 1
        vel = self.velocity(lo, hi)
        acc = self.velocity(lo, hi, "acceleration")
        speed = None
        if vel is not None:
            speed = {"t_s": ((np.arange(lo, hi) - lo) / self.rate_hz).tolist(), "velocity_m_s": vel.tolist(),
                     "acceleration_m_s2": acc.tolist() if acc is not None else None,
                     "t_finish_s": r.t_finish_s - r.t_catch_s}
        return {**base, "stroke": r.index, "t_catch_s": r.t_catch_s, "oars": oars, "boat_speed": speed}


# -- the dashboard (every boat) and its reader ------------------------------------------------------------------


def _has_samples(directory: Path) -> bool:
    return any(True for _ in directory.glob("*.jsonl"))


class Dashboard:
    def __init__(self, store: Path, rate_hz: float = DEFAULT_RATE_HZ, moment_arm_m: float = DEFAULT_MOMENT_ARM_M,
                 poll_s: float = 0.5) -> None:
        if not store.exists():
            raise StoreError(f"store {store} does not exist (give the directory `orac shore --out` writes)")
        if not store.is_dir():
            raise StoreError(f"store {store} is not a directory")
        self.store = store
        self.rate_hz = rate_hz
        self.moment_arm_m = moment_arm_m
        self.poll_s = poll_s
        self.lock = threading.Lock()
        self.boats: dict[str, BoatStore] = {}
        self.error: str | None = None
        self.passes = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def _scan(self) -> None:
        dirs: list[tuple[str, Path]] = []
        if _has_samples(self.store):
            dirs.append((self.store.resolve().name or "boat", self.store))
        else:
            dirs.extend((d.name, d) for d in sorted(self.store.iterdir()) if d.is_dir() and _has_samples(d))
        for name, d in dirs:
            if name not in self.boats:
                boat = BoatStore(name, d, self.rate_hz, self.moment_arm_m)
                with self.lock:
                    self.boats[name] = boat

    def refresh(self) -> bool:
        """One pass of the reader: find boats, read what their files gained, update strokes; True if more waits."""
        self._scan()
        more = False
        for boat in list(self.boats.values()):
            more |= boat.read(self.lock)
            boat.update_strokes(self.lock)
        self.passes += 1
        return more

    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                more = self.refresh()
                if not more:
                    self._stop.wait(self.poll_s)
        except BaseException:
            self.error = "the store reader stopped: " + traceback.format_exc()
            print(f"orac dashboard: {self.error}", file=sys.stderr, flush=True)

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="dashboard-reader", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)

    def check(self) -> None:
        """Raise ReaderFailed if the reader has failed or is not running."""
        if self.error is not None:
            raise ReaderFailed(self.error)
        if self._thread is not None and not self._thread.is_alive() and not self._stop.is_set():
            raise ReaderFailed("the store reader is not running")

    def boat(self, name: str) -> BoatStore:
        b = self.boats.get(name)
        if b is None:
            raise NotFound(f"no boat {name!r} in {self.store} (boats: {', '.join(sorted(self.boats)) or 'none yet'})")
        return b

    # -- the API ------------------------------------------------------------------------------------------------

    def api(self, parts: list[str], query: dict[str, list[str]]) -> dict[str, Any]:
        self.check()
        with self.lock:
            if parts == ["boats"]:
                return {"store": str(self.store), "reader_passes": self.passes,
                        "boats": [b.summary() for _, b in sorted(self.boats.items())]}
            if len(parts) == 2:
                boat = self.boat(parts[0])
                if parts[1] == "strokes":
                    last = _int_arg(query, "last", 0)
                    if last < 0:
                        raise BadRequest("last must be 0 (all) or positive")
                    return boat.strokes_json(last or None)
                if parts[1] == "latest":
                    return boat.latest_json()
                if parts[1] == "curves":
                    return boat.curves_json(_int_arg(query, "stroke", -1))
        raise NotFound("unknown endpoint /api/" + "/".join(parts))


def _int_arg(query: dict[str, list[str]], name: str, default: int) -> int:
    values = query.get(name)
    if not values:
        return default
    try:
        return int(values[-1])
    except ValueError:
        raise BadRequest(f"{name}={values[-1]!r} is not an integer") from None


# -- HTTP -------------------------------------------------------------------------------------------------------


class _Handler(BaseHTTPRequestHandler):
    dashboard: Dashboard
    server_version = "orac-dashboard/1"

    def _send(self, status: int, body: bytes, content_type: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def _json(self, status: int, obj: Any) -> None:
        self._send(status, json.dumps(clean(obj), allow_nan=False, separators=(",", ":")).encode(),
                   "application/json")

    def do_GET(self) -> None:  # http.server's name for it
        url = urlsplit(self.path)
        parts = [unquote(p) for p in url.path.split("/") if p]
        try:
            if not parts or parts == ["index.html"]:
                self._send(200, PAGE.encode(), "text/html; charset=utf-8")
                return
            if parts[0] != "api":
                raise NotFound(f"no page {url.path}")
            self._json(200, self.dashboard.api(parts[1:], parse_qs(url.query)))
        except NotFound as exc:
            self._json(404, {"error": str(exc)})
        except ReaderFailed as exc:
            self._json(500, {"error": str(exc)})
        except BadRequest as exc:
            self._json(400, {"error": str(exc)})
        except Exception:
            self._json(500, {"error": traceback.format_exc()})

    def log_message(self, format: str, *args: Any) -> None:  # quiet: the page polls every second
        pass


def make_server(dashboard: Dashboard, host: str = "127.0.0.1", port: int = 8080) -> ThreadingHTTPServer:
    handler = type("DashboardHandler", (_Handler,), {"dashboard": dashboard})
    server = ThreadingHTTPServer((host, port), handler)
    server.daemon_threads = True
    return server


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac dashboard", description="live web dashboard over a shore store")
    parser.add_argument("--store", type=Path, required=True,
                        help="a shore store (orac shore --out DIR), or a directory of them (many boats)")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--port", type=int, default=8080, help="port (default 8080; 0 picks a free one)")
    parser.add_argument("--rate-hz", type=float, default=DEFAULT_RATE_HZ,
                        help="sample rate when the session's start event does not give it (default 100)")
    parser.add_argument("--moment-arm", type=float, default=DEFAULT_MOMENT_ARM_M,
                        help=f"pin force to handle moment arm for work, m (default {DEFAULT_MOMENT_ARM_M:.4f}: "
                             "h(l-h)/l of a 2.89 m scull with 0.88 m inboard; see shore/strokes.py)")
    parser.add_argument("--poll", type=float, default=0.5, help="seconds between reads of the store (default 0.5)")
    args = parser.parse_args(argv)
    try:
        dashboard = Dashboard(args.store, rate_hz=args.rate_hz, moment_arm_m=args.moment_arm, poll_s=args.poll)
    except StoreError as exc:
        print(f"orac dashboard: {exc}", file=sys.stderr)
        return 2
    try:
        server = make_server(dashboard, args.host, args.port)
    except OSError as exc:
        print(f"orac dashboard: cannot listen on {args.host}:{args.port}: {exc}", file=sys.stderr)
        return 2
    dashboard.start()
    host, port = str(server.server_address[0]), int(server.server_address[1])
    print(f"orac dashboard: serving {args.store} on http://{host}:{port}/ (Ctrl-C stops)", file=sys.stderr, flush=True)
    try:
        server.serve_forever(poll_interval=0.25)
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
        dashboard.stop()
    return 0


PAGE = r"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>ORAC dashboard</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
 body{font-family:system-ui,sans-serif;margin:0;background:#f4f5f7;color:#1d2330}
 header{background:#13315c;color:#fff;padding:8px 16px;display:flex;gap:16px;align-items:center;flex-wrap:wrap}
 header h1{font-size:18px;margin:0} select{font-size:14px}
 #status{font-size:13px;opacity:.85}
 #error{display:none;background:#b00020;color:#fff;padding:8px 16px;white-space:pre-wrap;font-family:monospace}
 main{display:grid;grid-template-columns:repeat(auto-fit,minmax(460px,1fr));gap:12px;padding:12px}
 section{background:#fff;border-radius:6px;padding:8px 12px;box-shadow:0 1px 2px rgba(0,0,0,.1)}
 section h2{font-size:15px;margin:4px 0 8px} canvas{width:100%;height:300px}
 table{border-collapse:collapse;font-size:12px;width:100%} th,td{padding:2px 5px;text-align:right}
 th{background:#e8ebf0;position:sticky;top:0} tr:nth-child(even){background:#f7f8fa}
 td.l,th.l{text-align:left} .bad{color:#b00020} .wide{grid-column:1/-1} .scroll{max-height:360px;overflow:auto}
 .legend span{display:inline-block;margin-right:12px;font-size:12px}
</style></head><body>
<header><h1>ORAC</h1><label>boat <select id="boat"></select></label>
<label>table oar <select id="oar"></select></label><span id="status">connecting...</span></header>
<div id="error"></div>
<main>
<section><h2>Force - angle, last stroke (pin force N against sweep deg)</h2><canvas id="fa"></canvas>
<div class="legend" id="legend"></div></section>
<section><h2>Boat speed through the stroke (m/s against s from the catch)</h2><canvas id="speed"></canvas>
<div id="speedinfo" style="font-size:12px"></div></section>
<section class="wide"><h2>Strokes</h2><div class="scroll"><table id="strokes"></table></div></section>
<section class="wide"><h2>Completeness (samples stored / expected)</h2><div id="complete"></div>
<div class="scroll"><table id="nodes"></table></div></section>
</main>
<script>
"use strict";
const COLORS = ["#1f77b4","#d62728","#2ca02c","#ff7f0e","#9467bd","#8c564b","#e377c2","#17becf","#7f7f7f","#bcbd22"];
let boat = null, oarSel = null;
const $ = id => document.getElementById(id);
function fmt(v, d) { return (v === null || v === undefined) ? "-" : Number(v).toFixed(d); }
function esc(s) { return String(s).replace(/[&<>"]/g, c => ({"&":"&amp;","<":"&lt;",">":"&gt;","\"":"&quot;"}[c])); }
async function getJSON(url) {
  const r = await fetch(url, {cache: "no-store"});
  let body; try { body = await r.json(); } catch (e) { body = {error: r.status + " " + r.statusText}; }
  if (!r.ok) throw new Error(url + ": " + (body.error || r.statusText));
  return body;
}
function showError(msg) { const e = $("error"); e.textContent = msg; e.style.display = msg ? "block" : "none"; }
function fill(sel, values, current) {
  const want = values.join("|");
  if (sel.dataset.values !== want) {
    sel.innerHTML = values.map(v => `<option>${esc(v)}</option>`).join(""); sel.dataset.values = want;
  }
  if (current !== null && values.includes(current)) sel.value = current;
  return values.length ? sel.value : null;
}
function plot(canvas, series, opts) {
  const dpr = window.devicePixelRatio || 1, w = canvas.clientWidth, h = canvas.clientHeight;
  canvas.width = w * dpr; canvas.height = h * dpr;
  const g = canvas.getContext("2d"); g.setTransform(dpr, 0, 0, dpr, 0, 0); g.clearRect(0, 0, w, h);
  const L = 50, R = 10, T = 10, B = 32;
  let xs = [], ys = [];
  for (const s of series) for (let i = 0; i < s.x.length; i++)
    if (s.x[i] !== null && s.y[i] !== null) { xs.push(s.x[i]); ys.push(s.y[i]); }
  g.font = "12px sans-serif"; g.fillStyle = "#555";
  if (!xs.length) { g.fillText(opts.empty || "no data yet", L + 10, T + 20); return; }
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys, opts.ymin ?? Infinity),
      y1 = Math.max(...ys);
  if (x1 === x0) x1 = x0 + 1; if (y1 === y0) y1 = y0 + 1;
  const py = (y1 - y0) * 0.05; y0 -= py; y1 += py;
  const X = x => L + (x - x0) / (x1 - x0) * (w - L - R), Y = y => h - B - (y - y0) / (y1 - y0) * (h - T - B);
  g.strokeStyle = "#ddd"; g.lineWidth = 1;
  for (const [a, b, n, axis] of [[x0, x1, 6, "x"], [y0, y1, 5, "y"]]) {
    const step = niceStep((b - a) / n);
    for (let v = Math.ceil(a / step) * step; v <= b; v += step) {
      g.beginPath();
      if (axis === "x") { g.moveTo(X(v), T); g.lineTo(X(v), h - B); g.fillText(+v.toFixed(3), X(v) - 10, h - B + 14); }
      else { g.moveTo(L, Y(v)); g.lineTo(w - R, Y(v)); g.fillText(+v.toFixed(3), 4, Y(v) + 4); }
      g.stroke();
    }
  }
  g.fillText(opts.xlabel, w / 2 - 20, h - 4);
  for (const s of series) {
    g.strokeStyle = s.color; g.lineWidth = 2; g.beginPath(); let pen = false;
    for (let i = 0; i < s.x.length; i++) {
      if (s.x[i] === null || s.y[i] === null) { pen = false; continue; }
      if (pen) g.lineTo(X(s.x[i]), Y(s.y[i])); else { g.moveTo(X(s.x[i]), Y(s.y[i])); pen = true; }
    }
    g.stroke();
    for (const m of (s.marks || [])) {
      g.fillStyle = s.color; g.beginPath(); g.arc(X(m[0]), Y(m[1]), 4, 0, 7); g.fill();
    }
  }
}
function niceStep(raw) { const p = Math.pow(10, Math.floor(Math.log10(raw))); const f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p; }
function drawCurves(c) {
  const series = [], legend = [];
  Object.entries(c.oars || {}).forEach(([name, o], k) => {
    const color = COLORS[k % COLORS.length];
    legend.push(`<span style="color:${color}">&#9632; ${esc(name)}${o.stroke === null ? " (no matching stroke)" :
      " stroke " + o.stroke + (o.complete ? "" : " [" + o.flags.join(", ") + "]")}</span>`);
    if (o.stroke !== null) series.push({x: o.angle_deg, y: o.force_n, color});
  });
  plot($("fa"), series, {xlabel: "sweep (deg, catch negative)", ymin: 0,
                         empty: c.stroke === null ? "no complete stroke yet" : "no force data"});
  $("legend").innerHTML = legend.join("") +
    (c.stroke === null ? "" : ` <span>reference ${esc(c.reference)} stroke ${c.stroke}</span>`);
  const s = c.boat_speed;
  plot($("speed"), s ? [{x: s.t_s, y: s.velocity_m_s, color: "#13315c"}] : [],
       {xlabel: "time from the catch (s)",
        empty: s ? "no speed data" : "no boat velocity (motion stream) in this store"});
  $("speedinfo").textContent = s ? `finish at ${fmt(s.t_finish_s, 2)} s` : "";
}
function drawStrokes(st) {
  const oars = Object.keys(st.oars);
  oarSel = fill($("oar"), oars, oarSel || st.reference);
  const t = $("strokes");
  if (!oarSel) { t.innerHTML = "<tr><td class=l>no oar data in this store</td></tr>"; return; }
  const o = st.oars[oarSel], sync = {};
  for (const r of st.synchrony) sync[r.stroke] = r;
  const refRows = (st.oars[st.reference] || {strokes: []}).strokes;
  const head = ["#", "t (s)", "rate (spm)", "drive (s)", "ratio", "catch (deg)", "finish (deg)", "total",
    "catch slip", "release slip", "eff. angle", "peak F (N)", "avg F (N)", "angle pk F", "work (J)", "power (W)",
    "split /500m", "dist/stroke (m)", "speed var %", "catch factor (ms)", "peak foot F (N)", "sync (ms)", "flags"];
  const rows = o.strokes.slice().reverse().map(s => {
    let off = null;
    for (const r of refRows)
      if (Math.abs(r.t_catch_s - s.t_catch_s) < 0.3 && sync[r.index]) off = sync[r.index].catch_offset_ms[oarSel];
    const sp = s.split_500m_s;
    const split = sp === null ? "-" : Math.floor(sp / 60) + ":" + (sp % 60).toFixed(1).padStart(4, "0");
    const cells = [s.index, fmt(s.t_catch_s, 2), fmt(s.rate_spm, 1), fmt(s.drive_time_s, 2), fmt(s.ratio, 2),
      fmt(s.catch_angle_deg, 1), fmt(s.finish_angle_deg, 1), fmt(s.total_angle_deg, 1), fmt(s.catch_slip_deg, 1),
      fmt(s.release_slip_deg, 1), fmt(s.effective_angle_deg, 1), fmt(s.peak_force_n, 0), fmt(s.average_force_n, 0),
      fmt(s.angle_peak_force_deg, 1), fmt(s.work_j, 0), fmt(s.power_w, 0), split, fmt(s.distance_per_stroke_m, 2),
      fmt(s.speed_variation_pct, 1), fmt(s.catch_factor_ms, 0), fmt(s.peak_foot_force_n, 0), fmt(off, 0)];
    return `<tr class="${s.complete ? "" : "bad"}">` + cells.map(c => `<td>${c}</td>`).join("") +
      `<td class=l>${esc(s.flags.join(", "))}</td></tr>`;
  });
  t.innerHTML = "<tr>" + head.map(h => `<th>${h}</th>`).join("") + "</tr>" + rows.join("") +
    (rows.length ? "" : `<tr><td class=l colspan=${head.length}>no stroke yet</td></tr>`);
}
function drawLatest(lt) {
  const c = lt.completeness;
  $("complete").textContent = `${c.stored} of ${c.expected} samples stored` +
    (c.fraction === null ? "" : ` (${(100 * c.fraction).toFixed(2)} %)`) +
    (c.samples_expected ? `, session of ${c.samples_expected} samples`
                        : ", session length not yet known (expected = newest seq)") +
    (c.ended ? ", session ended" : "") + (c.malformed_lines ? `, ${c.malformed_lines} malformed line(s)` : "");
  const shown = v => typeof v === "number" ? +v.toFixed(3) : v;
  const rows = Object.entries(c.nodes).map(([n, s]) => {
    const values = Object.entries(lt.nodes[n].values).slice(0, 6).map(([k, v]) => k + "=" + shown(v)).join(" ");
    return `<tr class="${s.missing || s.malformed ? "bad" : ""}"><td class=l>${esc(n)}</td>` +
      [s.stored, s.expected, s.missing, s.newest_seq, s.malformed].map(x => `<td>${x}</td>`).join("") +
      `<td class=l>${esc(s.malformed_examples.join("; "))}</td><td class=l>${esc(values)}</td></tr>`;
  });
  $("nodes").innerHTML = "<tr><th class=l>node</th><th>stored</th><th>expected</th><th>missing</th>" +
    "<th>newest seq</th><th>malformed</th><th class=l>malformed lines</th><th class=l>latest values</th></tr>" +
    rows.join("");
}
async function tick() {
  try {
    const boats = await getJSON("/api/boats");
    boat = fill($("boat"), boats.boats.map(b => b.boat), boat);
    if (!boat) { $("status").textContent = "no boat in " + boats.store + " yet"; showError(""); return; }
    const b = encodeURIComponent(boat);
    const [st, lt, cv] = await Promise.all([getJSON(`/api/${b}/strokes?last=30`), getJSON(`/api/${b}/latest`),
                                           getJSON(`/api/${b}/curves?stroke=-1`)]);
    drawStrokes(st); drawLatest(lt); drawCurves(cv);
    $("status").textContent = `${boat}: seq ${lt.newest_seq} (${fmt(lt.time_s, 1)} s), ` +
      `${st.reference ? st.oars[st.reference].count : 0} strokes, updated ${new Date().toLocaleTimeString()}`;
    showError("");
  } catch (e) {
    showError(String(e.message || e));
  } finally {
    setTimeout(tick, 1000);
  }
}
$("boat").onchange = () => { boat = $("boat").value; oarSel = null; };
$("oar").onchange = () => { oarSel = $("oar").value; };
tick();
</script></body></html>
"""
