"""``orac calibrate KIND [OPTIONS]``: the calibration of one instrument kind (``orac.instruments.CALIBRATIONS``:
src/orac/instruments/<kind>/calibrate.py), run with its own options."""

from __future__ import annotations

import importlib
import sys

from orac.instruments import CALIBRATIONS


def main(argv: list[str] | None = None) -> int:
    rest = list(sys.argv[1:] if argv is None else argv)
    if not rest or rest[0].startswith("-"):
        print("usage: orac calibrate KIND [OPTIONS]   (KIND: oarlock, stretcher, oarangle, boat)", file=sys.stderr)
        return 2
    if rest[0] not in CALIBRATIONS:
        print(f"orac calibrate: no calibration for {rest[0]!r}; choose one of {', '.join(CALIBRATIONS)}",
              file=sys.stderr)
        return 2
    result: int = importlib.import_module(CALIBRATIONS[rest[0]]).main(rest[1:])
    return result
