"""Shared test vectors (src/orac/protocol/vectors/*.json): frames and the values they decode to.

The C side checks the same file in nodes/tests/test_vectors.c (generated header); this
side decodes with the gateway's tables (orac.protocol.generated). No bus needed.
"""

from __future__ import annotations

import json

import pytest

from orac.protocol import VECTORS_DIR
from orac.protocol.generated import BY_KIND

VECTORS = sorted(VECTORS_DIR.glob("*.json"))


def _cases() -> list[tuple[str, dict[str, object]]]:
    out = []
    for path in VECTORS:
        doc = json.loads(path.read_text())
        for case in doc["pdo"]:
            out.append((str(doc["kind"]), case))
    return out


@pytest.mark.parametrize(("kind", "case"), _cases(), ids=lambda c: c["name"] if isinstance(c, dict) else str(c))
def test_pdo_vector_decodes(kind: str, case: dict[str, object]) -> None:
    tables = BY_KIND[kind]
    layout = next(p for p in tables.tpdos if p.number == case["tpdo"])
    frame = bytes.fromhex(str(case["frame"]))
    assert len(frame) == layout.length
    decoded = layout.decode(frame)
    expected = case["physical"]
    assert isinstance(expected, dict)
    for key, value in expected.items():
        assert decoded[key] == pytest.approx(float(value), abs=1e-9), key
    raw = case["raw"]
    assert isinstance(raw, dict)
    assert [int(raw[f.key]) for f in layout.fields] == list(layout.unpack_raw(frame))


def test_vectors_exist() -> None:
    assert VECTORS, "no src/orac/protocol/vectors/*.json"
