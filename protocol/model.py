"""The protocol model: every ORAC node's object dictionary and PDO layout.

One TOML file per node kind in ``protocol/nodes/`` is the single source of
truth. This module loads it, adds the CiA 301 communication objects every
ORAC node carries (identity, heartbeat, PDO parameters derived from the PDO
table), validates everything and hands a typed model to the emitters
(C tables, EDS, Python decoding tables).
"""

from __future__ import annotations

import struct
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

NODES_DIR = Path(__file__).resolve().parent / "nodes"

VENDOR_ID = 0x4F524143  # "ORAC"; not a CiA-assigned number (none is, for open projects)

# CANopen data types: (CiA 301 data type index, struct code, size in bytes)
DATA_TYPES: dict[str, tuple[int, str, int]] = {
    "BOOLEAN": (0x0001, "?", 1),
    "INTEGER8": (0x0002, "b", 1),
    "INTEGER16": (0x0003, "h", 2),
    "INTEGER32": (0x0004, "i", 4),
    "UNSIGNED8": (0x0005, "B", 1),
    "UNSIGNED16": (0x0006, "H", 2),
    "UNSIGNED32": (0x0007, "I", 4),
    "REAL32": (0x0008, "f", 4),
    "VISIBLE_STRING": (0x0009, "s", 0),
    "OCTET_STRING": (0x000A, "s", 0),
    "INTEGER64": (0x0015, "q", 8),
    "UNSIGNED64": (0x001B, "Q", 8),
    "REAL64": (0x0011, "d", 8),
}

ACCESS = ("ro", "wo", "rw", "const")


class ProtocolError(ValueError):
    """A node definition is inconsistent; the message names file, object and problem."""


@dataclass(frozen=True)
class Entry:
    """One value in the object dictionary (a VAR, or one subindex of a record)."""

    index: int
    sub: int
    name: str
    type: str
    access: str
    default: int | float | str
    pdo: bool = False
    scale: float = 1.0
    unit: str = ""
    min: int | float | None = None
    max: int | float | None = None
    flags: str | None = None

    @property
    def size(self) -> int:
        size = DATA_TYPES[self.type][2]
        if size == 0:
            return len(str(self.default).encode())
        return size

    @property
    def struct_code(self) -> str:
        return DATA_TYPES[self.type][1]

    @property
    def bits(self) -> int:
        return self.size * 8

    @property
    def key(self) -> str:
        """Machine name: lower-case words joined by underscores."""
        return "".join(c if c.isalnum() else "_" for c in self.name.lower()).strip("_").replace("__", "_")


@dataclass(frozen=True)
class Object:
    """A VAR (single entry with sub 0) or a RECORD/ARRAY (sub 0 = highest subindex)."""

    index: int
    name: str
    entries: tuple[Entry, ...]
    is_record: bool

    def entry(self, sub: int) -> Entry:
        for e in self.entries:
            if e.sub == sub:
                return e
        raise KeyError(f"0x{self.index:04X}:{sub} not defined")


@dataclass(frozen=True)
class Pdo:
    number: int  # 1..
    transmission_type: int
    mapping: tuple[Entry, ...]
    cob_base: int  # 0x180, 0x280, ... (node id is added)

    @property
    def length(self) -> int:
        return sum(e.size for e in self.mapping)

    @property
    def struct_format(self) -> str:
        return "<" + "".join(e.struct_code for e in self.mapping)


@dataclass(frozen=True)
class Node:
    name: str
    description: str
    default_node_id: int
    product_code: int
    revision: int
    device_name: str
    hardware_version: str
    software_version: str
    stimulus_columns: tuple[str, ...]
    objects: tuple[Object, ...]
    tpdos: tuple[Pdo, ...]
    flags: dict[str, dict[int, str]] = field(default_factory=dict)

    def object(self, index: int) -> Object:
        for o in self.objects:
            if o.index == index:
                return o
        raise KeyError(f"0x{index:04X} not in node {self.name}")

    def entry(self, index: int, sub: int) -> Entry:
        return self.object(index).entry(sub)


def _var(index: int, name: str, type_: str, access: str, default: int | float | str, **kw: object) -> Object:
    return Object(index, name, (Entry(index, 0, name, type_, access, default, **kw),), False)  # type: ignore[arg-type]


def _record(index: int, name: str, entries: Sequence[tuple[str, str, str, int | float | str]]) -> Object:
    subs = [Entry(index, 0, "Highest sub-index supported", "UNSIGNED8", "const", len(entries))]
    for i, (n, t, a, d) in enumerate(entries, start=1):
        subs.append(Entry(index, i, n, t, a, d))
    return Object(index, name, tuple(subs), True)


def communication_objects(node: dict[str, object], tpdos: list[Pdo]) -> list[Object]:
    """The CiA 301 communication profile area every ORAC node carries."""
    objs: list[Object] = [
        _var(0x1000, "Device type", "UNSIGNED32", "ro", 0),
        _var(0x1001, "Error register", "UNSIGNED8", "ro", 0),
        _var(0x1005, "COB-ID SYNC", "UNSIGNED32", "rw", 0x80),
        _var(0x1008, "Manufacturer device name", "VISIBLE_STRING", "const", str(node["device_name"])),
        _var(0x1009, "Manufacturer hardware version", "VISIBLE_STRING", "const", str(node["hardware_version"])),
        _var(0x100A, "Manufacturer software version", "VISIBLE_STRING", "const", str(node["software_version"])),
        _var(0x1017, "Producer heartbeat time", "UNSIGNED16", "rw", 1000, unit="ms"),
        _record(
            0x1018,
            "Identity object",
            [
                ("Vendor-ID", "UNSIGNED32", "ro", VENDOR_ID),
                ("Product code", "UNSIGNED32", "ro", int(node["product_code"])),  # type: ignore[call-overload]
                ("Revision number", "UNSIGNED32", "ro", int(node["revision"])),  # type: ignore[call-overload]
                ("Serial number", "UNSIGNED32", "ro", 0),
            ],
        ),
    ]
    for p in tpdos:
        objs.append(
            _record(
                0x1800 + p.number - 1,
                f"TPDO{p.number} communication parameter",
                [
                    ("COB-ID used by TPDO", "UNSIGNED32", "rw", p.cob_base),  # + node id at run time
                    ("Transmission type", "UNSIGNED8", "rw", p.transmission_type),
                    ("Inhibit time", "UNSIGNED16", "rw", 0),
                    ("Reserved", "UNSIGNED8", "rw", 0),
                    ("Event timer", "UNSIGNED16", "rw", 0),
                    ("SYNC start value", "UNSIGNED8", "rw", 0),
                ],
            )
        )
    for p in tpdos:
        maps = [
            (f"Mapped object {i}", "UNSIGNED32", "rw", (e.index << 16) | (e.sub << 8) | e.bits)
            for i, e in enumerate(p.mapping, start=1)
        ]
        rec = _record(0x1A00 + p.number - 1, f"TPDO{p.number} mapping parameter", maps)
        # sub 0 of a mapping record is the number of mapped objects and is writable
        sub0 = Entry(rec.index, 0, "Number of mapped objects", "UNSIGNED8", "rw", len(maps))
        objs.append(Object(rec.index, rec.name, (sub0, *rec.entries[1:]), True))
    return objs


def _int(v: object, what: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ProtocolError(f"{what}: expected an integer, got {v!r}")
    return v


def load(path: Path) -> Node:
    """Load and validate one node definition."""
    try:
        raw = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ProtocolError(f"{path.name}: not valid TOML: {exc}") from exc
    where = path.name
    node = raw.get("node")
    if not isinstance(node, dict):
        raise ProtocolError(f"{where}: missing [node] table")
    for key in ("name", "default_node_id", "product_code", "revision", "device_name"):
        if key not in node:
            raise ProtocolError(f"{where}: [node] lacks '{key}'")
    nid = _int(node["default_node_id"], f"{where}: node.default_node_id")
    if not 1 <= nid <= 127:
        raise ProtocolError(f"{where}: node.default_node_id {nid} outside 1..127")

    app_objects: list[Object] = []
    for o in raw.get("objects", []):
        index = _int(o.get("index"), f"{where}: object index")
        if not 0x2000 <= index <= 0x9FFF:
            raise ProtocolError(f"{where}: object 0x{index:04X}: application objects live in 0x2000-0x9FFF")
        entries = o.get("entries", [])
        subs: list[Entry] = []
        for e in entries:
            what = f"{where}: 0x{index:04X}:{e.get('sub')}"
            t = e.get("type")
            if t not in DATA_TYPES:
                raise ProtocolError(f"{what}: unknown type {t!r}")
            if e.get("access") not in ACCESS:
                raise ProtocolError(f"{what}: access must be one of {ACCESS}")
            sub = _int(e.get("sub"), what)
            if not 1 <= sub <= 254:
                raise ProtocolError(f"{what}: record subindex must be 1..254")
            ent = Entry(
                index=index,
                sub=sub,
                name=str(e["name"]),
                type=t,
                access=e["access"],
                default=e.get("default", 0),
                pdo=bool(e.get("pdo", False)),
                scale=float(e.get("scale", 1.0)),
                unit=str(e.get("unit", "")),
                min=e.get("min"),
                max=e.get("max"),
                flags=e.get("flags"),
            )
            if ent.min is not None and ent.max is not None and ent.min > ent.max:
                raise ProtocolError(f"{what}: min > max")
            if ent.min is not None and isinstance(ent.default, (int, float)) and ent.default < ent.min:
                raise ProtocolError(f"{what}: default below min")
            if ent.max is not None and isinstance(ent.default, (int, float)) and ent.default > ent.max:
                raise ProtocolError(f"{what}: default above max")
            subs.append(ent)
        if sorted(s.sub for s in subs) != list(range(1, len(subs) + 1)):
            raise ProtocolError(f"{where}: 0x{index:04X}: subindices must run 1..N without gaps")
        sub0 = Entry(index, 0, "Highest sub-index supported", "UNSIGNED8", "const", len(subs))
        app_objects.append(Object(index, str(o["name"]), (sub0, *sorted(subs, key=lambda s: s.sub)), True))

    def find(index: int, sub: int) -> Entry:
        for ob in app_objects:
            if ob.index == index:
                for en in ob.entries:
                    if en.sub == sub:
                        return en
        raise ProtocolError(f"{where}: PDO maps 0x{index:04X}:{sub}, which is not defined")

    tpdos: list[Pdo] = []
    for p in raw.get("tpdo", []):
        num = _int(p.get("number"), f"{where}: tpdo number")
        if not 1 <= num <= 4:
            raise ProtocolError(f"{where}: TPDO{num}: ORAC uses the pre-defined COB-IDs of TPDO1-4")
        mapping = tuple(find(i, s) for i, s in p.get("mapping", []))
        for m in mapping:
            if not m.pdo:
                raise ProtocolError(f"{where}: TPDO{num} maps 0x{m.index:04X}:{m.sub}, which is not PDO-mappable")
        pdo = Pdo(num, _int(p.get("transmission_type", 1), f"{where}: TPDO{num}"), mapping, 0x180 + 0x100 * (num - 1))
        if pdo.length > 8:
            raise ProtocolError(f"{where}: TPDO{num} maps {pdo.length} bytes, more than 8")
        tpdos.append(pdo)

    flags: dict[str, dict[int, str]] = {}
    for fname, bits in raw.get("flags", {}).items():
        flags[fname] = {int(b): str(n) for b, n in bits.items()}
    for ob in app_objects:
        for en in ob.entries:
            if en.flags is not None and en.flags not in flags:
                raise ProtocolError(f"{where}: 0x{en.index:04X}:{en.sub} refers to undefined flags {en.flags!r}")

    objects = communication_objects(node, tpdos) + app_objects
    return Node(
        name=str(node["name"]),
        description=str(node.get("description", "")),
        default_node_id=nid,
        product_code=int(node["product_code"]),
        revision=int(node["revision"]),
        device_name=str(node["device_name"]),
        hardware_version=str(node.get("hardware_version", "")),
        software_version=str(node.get("software_version", "")),
        stimulus_columns=tuple(node.get("stimulus_columns", [])),
        objects=tuple(sorted(objects, key=lambda ob: ob.index)),
        tpdos=tuple(tpdos),
        flags=flags,
    )


def load_all() -> list[Node]:
    """Every node definition in protocol/nodes, sorted by name."""
    return sorted((load(p) for p in NODES_DIR.glob("*.toml")), key=lambda n: n.name)


def encode_value(entry: Entry, value: int | float | str) -> bytes:
    """Little-endian wire encoding of one OD value (as in SDO and PDO)."""
    if entry.type in ("VISIBLE_STRING", "OCTET_STRING"):
        return str(value).encode()
    return struct.pack("<" + entry.struct_code, value)
