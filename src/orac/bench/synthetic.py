"""A crew's bus traffic without a simulator: SYNC, every node's TPDOs and heartbeats, in chunks.

For the benchmarks that feed the gateway faster than any bus (``orac bench link``, ``orac bench soak``).
The values are not physics, but they look like sensor data to a compressor: each field a slow sine
through a fifth of its raw range plus a few counts of noise, status bytes mostly zero, so a recording's
size per hour is not flattered by all-zero frames. Frames come a chunk of SYNCs at a time, so a two-hour
session never sits in memory.
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import pairwise

import can
import numpy as np

from orac.gateway.canio import FrameBatch
from orac.protocol.crew import crew_for
from orac.protocol.generated import BY_KIND
from orac.protocol.tables import PdoLayout

# (kind, instance, node id) per node, from the crew model (src/orac/protocol/crew.py)
Crew = list[tuple[str, int, int]]


def crew_nodes(boat_type: str) -> Crew:
    return [(n.kind, n.instance, n.node_id) for n in crew_for(boat_type).nodes()]


SINGLE: Crew = crew_nodes("1x")
EIGHT: Crew = crew_nodes("8+")
CREWS = {"single": SINGLE, "eight": EIGHT}
BOAT_TYPES = {"single": "1x", "eight": "8+"}

_DTYPES = {"B": "u1", "b": "i1", "H": "u2", "h": "i2", "I": "u4", "i": "i4", "f": "f4", "Q": "u8", "q": "i8"}
Frame = tuple[float, int, bytes]  # kernel time, COB-ID, data


def _dtype(pdo: PdoLayout) -> np.dtype:
    fmt = pdo.struct_format.lstrip("<")
    return np.dtype([(f"f{i}", "<" + _DTYPES[c]) for i, c in enumerate(fmt)])


def _pdo_rows(pdo: PdoLayout, k: np.ndarray, counters: np.ndarray, rng: np.random.Generator,
              phase: float) -> np.ndarray:
    dt = _dtype(pdo)
    rows = np.zeros(len(k), dtype=dt)
    rows["f0"] = counters
    t = k / 100.0
    for i, f in enumerate(pdo.fields[1:], start=1):
        kind = dt[f"f{i}"]
        if f.flags is not None or kind.itemsize == 1:
            continue  # status and flag bytes: zero, as in a healthy session
        info = np.iinfo(kind) if kind.kind in "iu" else None
        span = 0.2 * ((info.max - info.min) if info is not None else 1000.0)
        centre = 0.0 if info is None or info.min < 0 else span
        v = centre + 0.5 * span * np.sin(2 * np.pi * 0.5 * t + phase + i) + rng.normal(0.0, 3.0, len(k))
        rows[f"f{i}"] = np.round(v) if info is not None else v
    return rows


def frames(crew: Crew, first: int, count: int, rate_hz: float = 100.0, seed: int = 1,
           t0: float = 1.7e9) -> list[Frame]:
    """SYNC ``first`` .. ``first + count - 1`` (0-based sample index) of the crew's traffic, in bus order."""
    rng = np.random.default_rng([seed, first])
    k = np.arange(first, first + count)
    counters = (k % 240 + 1).astype(np.uint8)
    per_node: list[list[tuple[int, list[bytes]]]] = []
    for j, (kind, _inst, node_id) in enumerate(crew):
        pdos = []
        for pdo in BY_KIND[kind].tpdos:
            rows = _pdo_rows(pdo, k, counters, rng, phase=0.7 * j)
            raw = rows.tobytes()
            n = rows.itemsize
            pdos.append((pdo.cob_id(node_id), [raw[i * n:(i + 1) * n] for i in range(count)]))
        per_node.append(pdos)
    out: list[Frame] = []
    for i in range(count):
        t_k = t0 + (first + i) / rate_hz
        out.append((t_k, 0x80, bytes([int(counters[i])])))
        for j, pdos in enumerate(per_node):
            for cob, data in pdos:
                out.append((t_k + 1e-4 * (j + 1), cob, data[i]))
        if (first + i) % 10 == 0:
            for j, (_kind, _inst, node_id) in enumerate(crew):
                out.append((t_k + 5e-3 + 1e-5 * j, 0x700 + node_id, b"\x05"))
    return out


def messages(chunk: list[Frame]) -> list[can.Message]:
    return [can.Message(timestamp=t, arbitration_id=cob, data=data, is_extended_id=False) for t, cob, data in chunk]


def chunks(crew: Crew, samples: int, chunk: int = 6000, rate_hz: float = 100.0, seed: int = 1) -> Iterator[list[Frame]]:
    """The whole session, ``chunk`` SYNCs at a time."""
    for first in range(0, samples, chunk):
        yield frames(crew, first, min(chunk, samples - first), rate_hz, seed)


def batches(chunk: list[Frame]) -> list[FrameBatch]:
    """The chunk as the receive path hands it on: one batch per SYNC and the frames that follow it."""
    n = len(chunk)
    us = np.array([round(t * 1e6) for t, _, _ in chunk], dtype=np.int64)
    ids = np.array([c for _, c, _ in chunk], dtype=np.uint32)
    dlc = np.array([len(d) for _, _, d in chunk], dtype=np.uint8)
    payload = np.zeros((n, 8), dtype=np.uint8)
    flat = b"".join(d.ljust(8, b"\0") for _, _, d in chunk)
    payload[:] = np.frombuffer(flat, dtype=np.uint8).reshape(n, 8)
    starts = [i for i, (_, c, _) in enumerate(chunk) if c == 0x80] + [n]
    if starts[0] != 0:
        starts.insert(0, 0)
    sec, usec = us // 1_000_000, us % 1_000_000
    return [FrameBatch(sec[a:b], usec[a:b], ids[a:b], dlc[a:b], payload[a:b]) for a, b in pairwise(starts) if b > a]
