"""Calibration records as a user keeps them: CSV with ``#`` comment lines, a header, one row per reading."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from orac.protocol.errors import CalibrationError


def read_columns(path: Path, need: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """Every column of a record (integers stay integers); CalibrationError naming what is wrong."""
    try:
        lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    except OSError as exc:
        raise CalibrationError(f"{path}: cannot read the record: {exc.strerror}") from None
    if len(lines) < 2:
        raise CalibrationError(f"{path}: no data rows (a header and one row per reading are needed)")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in need if c not in header]
    if missing:
        raise CalibrationError(f"{path}: column(s) {', '.join(missing)} missing (have {', '.join(header)})")
    try:
        rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    except ValueError as exc:
        raise CalibrationError(f"{path}: not a number: {exc}") from None
    if rows.shape[1] != len(header):
        raise CalibrationError(f"{path}: rows have {rows.shape[1]} values for {len(header)} columns")
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        col = rows[:, j]
        out[name] = col.astype(np.int64) if np.all(col == np.round(col)) and np.all(np.abs(col) < 2**53) else col
    return out
