"""Generate everything derived from src/orac/protocol/nodes/*.toml.

    python -m orac.protocol.generate          # write the generated files
    python -m orac.protocol.generate --check  # exit 1 naming each stale file

Emits per node: the C object-dictionary tables (nodes/apps/<node>/generated/; the
communication area's, the same for every node, once into nodes/core/generated/),
the EDS file (src/orac/protocol/eds/), and the Python decoding tables
(src/orac/protocol/generated/).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from orac.protocol import emit_c, emit_eds, emit_python, model
from orac.repo import ROOT


def _emitters() -> list[Callable[[model.Node], dict[str, str]]]:
    return [emit_c.emit, emit_eds.emit, emit_python.emit]


def outputs() -> dict[str, str]:
    nodes = model.load_all()
    files: dict[str, str] = {}
    for node in nodes:
        for emit in _emitters():
            files.update(emit(node))
    files.update(emit_python.emit_index(nodes))
    files.update(emit_c.emit_core(nodes))
    return files


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orac.protocol.generate", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if a generated file is missing or stale")
    args = parser.parse_args(argv)
    try:
        files = outputs()
    except model.ProtocolError as exc:
        print(f"protocol: {exc}", file=sys.stderr)
        return 2
    stale = []
    for rel, text in sorted(files.items()):
        path = ROOT / rel
        current = path.read_text() if path.exists() else None
        if current == text:
            continue
        if args.check:
            stale.append(rel)
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            print(f"wrote {rel}")
    if stale:
        print("generated files are stale (run `make generate`):\n  " + "\n  ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
