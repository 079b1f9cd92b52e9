"""One typed column layout per node kind, for the boat's record and the shore store alike.

Derived from the generated decoding tables (src/orac/protocol/generated, ``BY_KIND``): every TPDO field of a kind is
one column, in TPDO order, first occurrence kept (``sync_counter`` is mapped in every TPDO). A field's value
is ``raw x scale`` (src/orac/protocol/tables.py PdoLayout.decode), so a column stores the *raw integer code* (SQLite
packs small integers in 1-4 bytes instead of an 8-byte REAL; Parquet gets the struct's integer width) and a
reader gets the identical float back as ``float(raw) * scale``. :func:`encode` checks that round trip per
value; a value it does not reproduce exactly (a gateway that computed it, say) is not forced into the column
but left to the caller's overflow (src/orac/shore/store.py keeps such values in a JSON ``extra`` column), so nothing is
rounded or dropped.

Streams that are no node kind (the gateway's derived ``motion``) have no table: their values are plain
floating point columns, named as they arrive (:data:`REAL`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache

from orac.protocol.generated import BY_KIND

# struct code -> (Arrow/Parquet integer type name, signed)
_INT_TYPES = {"b": "int8", "B": "uint8", "h": "int16", "H": "uint16", "i": "int32", "I": "uint32",
              "q": "int64", "Q": "uint64"}  # fmt: skip
_NODE = re.compile(r"^([a-z_]+?)(\d*)$")


@dataclass(frozen=True)
class Column:
    """One value of a node kind's samples."""

    name: str
    code: str  # struct code of the raw value ("h", "I", ...), "d" for a plain float
    scale: float  # physical = raw * scale (1.0 for plain floats)
    unit: str = ""

    @property
    def integer(self) -> bool:
        return self.code in _INT_TYPES

    @property
    def arrow_type(self) -> str:
        """The pyarrow type name of the *physical* value: an unscaled integer stays an integer."""
        if self.integer and self.scale == 1.0:
            return _INT_TYPES[self.code]
        return "float64"

    @property
    def raw_arrow_type(self) -> str:
        return _INT_TYPES.get(self.code, "float64")

    def encode(self, value: object) -> int | float | None:
        """The stored form of ``value``, or None if the column cannot hold it exactly."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return None
        if not self.integer:
            return float(value)
        raw = round(float(value) / self.scale)
        return raw if float(raw) * self.scale == float(value) else None

    def decode(self, stored: int | float) -> float:
        return float(stored) * self.scale


REAL = "d"


def kind_of(node: str) -> str:
    """The node kind of a stream name: ``oarlock2`` -> ``oarlock``, ``motion`` -> ``motion``."""
    m = _NODE.match(node)
    return m.group(1) if m else node


@cache
def columns(kind: str) -> tuple[Column, ...]:
    """The typed columns of a node kind (empty for a stream that is no node kind)."""
    tables = BY_KIND.get(kind)
    if tables is None:
        return ()
    seen: dict[str, Column] = {}
    for pdo in tables.tpdos:
        codes = pdo.struct_format.lstrip("<>=!@")
        for f, code in zip(pdo.fields, codes, strict=True):
            if f.key not in seen:
                seen[f.key] = Column(f.key, code, f.scale, f.unit)
    return tuple(seen.values())


def real_column(name: str) -> Column:
    """A column for a value no table describes: stored as a float."""
    return Column(name, REAL, 1.0)
