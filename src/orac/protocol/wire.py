"""The compact wire format: one little-endian message per SYNC holding every stream of the boat.

The boat publishes one message per SYNC on ``orac/<boat>/sync``, records the same bytes in its record,
and serves them from history; shore decodes them with the session's schema, which travels in the
session's ``start`` event and is served on ``orac/<boat>/history/schema?session=S``. JSON remains for
events, status and commands only.

A message (all little-endian)::

    header   u8 version (=1) | u8 flags (bit 0: the gateway missed this SYNC, t is interpolated)
             | u32 seq | u8 sync_counter | f64 t (kernel time of the SYNC, s)          15 bytes
    then per stream, in schema order:
      node stream ("pdo"):  u8 expected | u8 present (bit k-1: TPDO k) | every TPDO's bytes as on the
                            bus, in TPDO order (zeros where not present): a fixed size per stream
      derived stream with declared fields ("f32"): u64 present (bit i: field i) | f32 per field (0 if absent)
      derived stream without ("json"): u16 length | that many bytes of UTF-8 JSON (the values object); 0 = none

The node streams' part of a message has a fixed size (``Schema.fixed_size``), so a batch of messages is
a matrix of bytes whose columns (one byte of one field) the recorder stores column by column.
The layouts come from the protocol tables (``src/orac/protocol/nodes/*.toml`` via ``orac.protocol.generated``), so
the wire and the EDS are generated from one source; a decoder in another language needs only the schema.
"""

from __future__ import annotations

import json
import struct
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from orac.protocol.errors import OracError
from orac.protocol.generated import BY_KIND
from orac.protocol.tables import PdoLayout

VERSION = 1
HEADER = struct.Struct("<BBIBd")
U16 = struct.Struct("<H")
FLAG_SYNC_MISSED = 1
# history replies: magic, flags (bit 0: final), recorded_upto, number of messages; then u16-prefixed messages
HISTORY_HEADER = struct.Struct("<2sBQI")
HISTORY_MAGIC = b"OH"


class WireError(OracError, ValueError):
    """A message or schema that does not decode."""


@dataclass(frozen=True)
class StreamSpec:
    """One stream of a session: a node's TPDOs (``kind`` names its tables) or a derived JSON stream."""

    name: str
    kind: str | None  # None: derived (f32 values of ``fields``, or JSON when it declares none)
    every: Mapping[int, int] = field(default_factory=dict)  # TPDO number -> on every Nth SYNC (from counter 1)
    fields: tuple[str, ...] = ()  # a derived stream's value names (at most 64), in wire order

    @property
    def pdos(self) -> tuple[PdoLayout, ...]:
        return BY_KIND[self.kind].tpdos if self.kind is not None else ()

    def expected_mask(self, counter: int) -> int:
        mask = 0
        for p in self.pdos:
            n = int(self.every.get(p.number, 1))
            if n == 1 or counter == 0 or (counter - 1) % n == 0:
                mask |= 1 << (p.number - 1)
        return mask

    def as_dict(self) -> dict[str, Any]:
        if self.kind is None and self.fields:
            return {"name": self.name, "type": "f32", "fields": list(self.fields)}
        if self.kind is None:
            return {"name": self.name, "type": "json"}
        every = {str(k): v for k, v in self.every.items()}
        return {"name": self.name, "type": "pdo", "kind": self.kind, "every": every,
                "pdos": [{"number": p.number, "format": p.struct_format,
                          "fields": [{"key": f.key, "scale": f.scale, "unit": f.unit} for f in p.fields]}
                         for p in self.pdos]}  # fmt: skip


def spec_for(name: str, kind: str | None = None, every: Mapping[int, int] | None = None) -> StreamSpec:
    """A stream's spec; without ``kind``, a node kind named by the stream (``seat1`` -> seat) or JSON."""
    if kind is None:
        base = name.rstrip("0123456789")
        kind = base if base in BY_KIND and base != name else None
    return StreamSpec(name, kind, dict(every or {}))


@dataclass
class Schema:
    streams: list[StreamSpec]

    def __post_init__(self) -> None:
        self.names = [s.name for s in self.streams]
        self.pdo_streams = [s for s in self.streams if s.kind is not None]
        self.f32_streams = [s for s in self.streams if s.kind is None and s.fields]
        self.json_streams = [s for s in self.streams if s.kind is None and not s.fields]
        for s in self.f32_streams:
            if len(s.fields) > 64 or len(set(s.fields)) != len(s.fields):
                raise WireError(f"stream {s.name}: at most 64 distinct fields, got {len(s.fields)}")
        # the fixed part first (header, then every node stream and f32 stream), the JSON streams after it
        self.streams = self.pdo_streams + self.f32_streams + self.json_streams
        self.sizes = {s.name: 2 + sum(p.length for p in s.pdos) for s in self.pdo_streams}
        self._f32 = {s.name: struct.Struct(f"<Q{len(s.fields)}f") for s in self.f32_streams}
        self._f32_index = {s.name: {k: i for i, k in enumerate(s.fields)} for s in self.f32_streams}
        self.fixed_size = (HEADER.size + sum(self.sizes.values())
                           + sum(st.size for st in self._f32.values()))
        self._expected = {s.name: [s.expected_mask(c) for c in range(256)] for s in self.pdo_streams}
        self._zeros = {s.name: bytes(self.sizes[s.name] - 2) for s in self.pdo_streams}
        # what encode needs per node stream, computed once: it runs for every stream of every SYNC
        self._enc = [(s.name, self._expected[s.name], self._zeros[s.name],
                      [(p.number, p.length, bytes(p.length), 1 << (p.number - 1), p) for p in s.pdos])
                     for s in self.pdo_streams]  # fmt: skip

    @classmethod
    def of(cls, streams: Iterable[StreamSpec | str]) -> Schema:
        return cls([s if isinstance(s, StreamSpec) else spec_for(s) for s in streams])

    def as_dict(self) -> dict[str, Any]:
        return {"wire": VERSION, "streams": [s.as_dict() for s in self.streams]}

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), separators=(",", ":"))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Schema:
        if int(d.get("wire", 0)) != VERSION:
            raise WireError(f"wire schema version {d.get('wire')!r}; this build reads {VERSION}")
        out = []
        for s in d["streams"]:
            if s["type"] == "json":
                out.append(StreamSpec(str(s["name"]), None))
            elif s["type"] == "f32":
                out.append(StreamSpec(str(s["name"]), None, fields=tuple(str(f) for f in s["fields"])))
            else:
                kind = str(s["kind"])
                if kind not in BY_KIND:
                    raise WireError(f"stream {s['name']}: unknown node kind {kind!r}")
                mine = [p.struct_format for p in BY_KIND[kind].tpdos]
                theirs = [p["format"] for p in s["pdos"]]
                if mine != theirs:
                    raise WireError(f"stream {s['name']}: TPDO layouts {theirs} differ from this build's {mine}")
                out.append(StreamSpec(str(s["name"]), kind, {int(k): int(v) for k, v in s.get("every", {}).items()}))
        return cls(out)

    # --- encoding (boat) --------------------------------------------------------------------------
    def encode(self, seq: int, counter: int, t: float, sync_missed: bool,
               samples: Mapping[str, Any]) -> bytes:
        """One SYNC's message. ``samples`` maps a stream name to an object with ``raw`` (TPDO number ->
        bytes as received) or ``values`` (physical values, packed here) and ``pdos_received``."""
        parts = [HEADER.pack(VERSION, FLAG_SYNC_MISSED if sync_missed else 0, seq, counter, t)]
        append = parts.append
        for name, expected_of, zeros, pdos in self._enc:
            expected = expected_of[counter]
            sample = samples.get(name)
            if sample is None:
                append(bytes((expected, 0)))
                append(zeros)
                continue
            raw: Mapping[int, bytes] = sample.raw
            present = 0
            body = []
            for number, length, zero, bit, p in pdos:
                data = raw.get(number)
                if data is None and number in sample.pdos_received:
                    data = pack_values(p, sample.values, counter)  # a sample built from values, not frames
                if data is None or len(data) != length:
                    body.append(zero)
                else:
                    body.append(data)
                    present |= bit
            append(bytes((expected, present)))
            parts.extend(body)
        for s in self.f32_streams:
            sample = samples.get(s.name)
            index = self._f32_index[s.name]
            row = [0.0] * len(s.fields)
            mask = 0
            if sample is not None:
                for k, v in sample.values.items():
                    i = index.get(k)
                    if i is None:
                        raise WireError(f"stream {s.name}: value {k!r} is not among its declared fields")
                    row[i] = v
                    mask |= 1 << i
            parts.append(self._f32[s.name].pack(mask, *row))
        for s in self.json_streams:
            sample = samples.get(s.name)
            if sample is None:
                parts.append(b"\0\0")
            else:
                text = json.dumps(sample.values, separators=(",", ":")).encode()
                parts.append(U16.pack(len(text)))
                parts.append(text)
        return b"".join(parts)

    # --- decoding (shore, history, exports) -------------------------------------------------------
    def decode(self, msg: bytes, session: str = "") -> tuple[int, dict[str, dict[str, Any]]]:
        """(seq, {stream: payload}) with each payload as the recorder and shore have always held it:
        ``seq``, ``sync_counter``, ``t``, ``valid``, ``missing``, ``values``, ``session`` (+ ``sync_missed``).
        Raises WireError for a message that does not decode with this schema."""
        try:
            return self._decode(msg, session)
        except WireError:
            raise
        except (struct.error, ValueError, IndexError, UnicodeDecodeError) as exc:
            raise WireError(f"message of {len(msg)} bytes does not decode: {exc}") from exc

    def _decode(self, msg: bytes, session: str) -> tuple[int, dict[str, dict[str, Any]]]:
        if len(msg) < self.fixed_size:
            raise WireError(f"message of {len(msg)} bytes, the schema's fixed part is {self.fixed_size}")
        version, flags, seq, counter, t = HEADER.unpack_from(msg, 0)
        if version != VERSION:
            raise WireError(f"message version {version}; this build reads {VERSION}")
        out: dict[str, dict[str, Any]] = {}
        pos = HEADER.size
        for s in self.pdo_streams:
            expected, present = msg[pos], msg[pos + 1]
            pos += 2
            values: dict[str, float] = {}
            missing = []
            for p in s.pdos:
                bit = 1 << (p.number - 1)
                if present & bit:
                    values.update(p.decode(msg[pos:pos + p.length]))
                elif expected & bit:
                    missing.append(f"{s.name}.tpdo{p.number}")
                pos += p.length
            if not present:
                missing = [f"{s.name}.all"]
            out[s.name] = _payload(seq, counter, t, flags, bool(present) and not missing, missing, values, session)
        for s in self.f32_streams:
            st = self._f32[s.name]
            mask, *row = st.unpack_from(msg, pos)
            pos += st.size
            values = {k: float(row[i]) for i, k in enumerate(s.fields) if mask >> i & 1}
            if mask:
                out[s.name] = _payload(seq, counter, t, flags, True, [], values, session)
            else:
                out[s.name] = _payload(seq, counter, t, flags, False, [f"{s.name}.all"], {}, session)
        for s in self.json_streams:
            if pos + 2 > len(msg):
                raise WireError(f"message of {len(msg)} bytes ends inside stream {s.name}")
            (n,) = U16.unpack_from(msg, pos)
            pos += 2
            if n:
                values = json.loads(msg[pos:pos + n])
                out[s.name] = _payload(seq, counter, t, flags, True, [], values, session)
            else:
                out[s.name] = _payload(seq, counter, t, flags, False, [f"{s.name}.all"], {}, session)
            pos += n
        if pos != len(msg):
            raise WireError(f"message of {len(msg)} bytes, decoded {pos}")
        return int(seq), out


def _payload(seq: int, counter: int, t: float, flags: int, valid: bool, missing: list[str],
             values: dict[str, Any], session: str) -> dict[str, Any]:
    p = {"seq": seq, "sync_counter": counter, "t": t, "valid": valid, "missing": missing, "values": values,
         "session": session}
    if flags & FLAG_SYNC_MISSED:
        p["sync_missed"] = True
    return p


def pack_values(pdo: PdoLayout, values: Mapping[str, float], counter: int) -> bytes:
    """A TPDO's bytes from physical values (for streams built without the raw frames)."""
    raw: list[int | float] = []
    for f, code in zip(pdo.fields, pdo.struct_format.lstrip("<"), strict=True):
        if f.key == "sync_counter":
            raw.append(counter)
            continue
        v = float(values.get(f.key, 0.0)) / f.scale
        if code in "fd":
            raw.append(v)
        else:
            size = struct.calcsize(code)
            lo, hi = (-(1 << (8 * size - 1)), (1 << (8 * size - 1)) - 1) if code.islower() else (0, (1 << 8 * size) - 1)
            raw.append(min(hi, max(lo, round(v))))
    return struct.pack(pdo.struct_format, *raw)


def message_seq(msg: bytes) -> int:
    return int(HEADER.unpack_from(msg, 0)[2])


def pack_history(messages: Sequence[bytes], final: bool, recorded_upto: int) -> bytes:
    parts = [HISTORY_HEADER.pack(HISTORY_MAGIC, 1 if final else 0, recorded_upto, len(messages))]
    for m in messages:
        parts.append(U16.pack(len(m)))
        parts.append(m)
    return b"".join(parts)


def unpack_history(data: bytes) -> tuple[list[bytes], bool, int]:
    """(messages, final, recorded_upto) of one history reply."""
    if len(data) < HISTORY_HEADER.size:
        raise WireError(f"history reply of {len(data)} bytes")
    magic, flags, upto, n = HISTORY_HEADER.unpack_from(data, 0)
    if magic != HISTORY_MAGIC:
        raise WireError("not a history reply")
    pos = HISTORY_HEADER.size
    out = []
    for _ in range(n):
        (size,) = U16.unpack_from(data, pos)
        pos += 2
        out.append(data[pos:pos + size])
        pos += size
    if pos != len(data):
        raise WireError(f"history reply of {len(data)} bytes, read {pos}")
    return out, bool(flags & 1), int(upto)


def split(messages: bytes) -> Iterator[bytes]:
    """u16-length-prefixed messages back to back (as the recorder's tail blocks hold them)."""
    pos = 0
    while pos < len(messages):
        (size,) = U16.unpack_from(messages, pos)
        yield messages[pos + 2:pos + 2 + size]
        pos += 2 + size
