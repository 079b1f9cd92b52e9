"""``orac calibrate stretcher``: fit the foot plate's 6x4 coefficient matrices from grid loadings.

The procedure is the thesis's (Williams 2001, 3.6): masses hung on a grid of
points of the plate, compressive and with the rig inverted (pull), shear
alone in both senses, and combined loads. Each channel obeys (eq. 3.12)

    V_j = F C_fj + (F x) C_xj + (F y) C_yj + S C_sj + o_j

and each column of coefficients is the least-squares solution over all
loadings (eq. 3.16, C_j = (F^T F)^-1 F^T V_j), here with the offset o_j as a
fifth unknown shared by both senses. Because the plate responds differently to
loads of either sense (3.9.2), two sets are fitted: push (normal force >= 0;
shear-only loads with S >= 0) and pull (normal force < 0; S < 0). The tool
reports each channel's residual and the column-orthogonality table of Tables
3.4/3.5 (cosine of the angle between each pair of columns of C; near +-1 means
the two loads are hard to tell apart, as the shear column of the thesis's
plate was) with the condition number, warns when a column is poorly
conditioned, refuses a singular matrix, writes a report with a plot, and
optionally writes the coefficients to the node over SDO and stores them.

Coefficients go to the node in SI: V/N for normal force and shear, V/(N m) for
the moments (x, y in metres from the plate centre). Record format (CSV, '#'
comments; what ``orac sim`` writes in ``calibration/stretcher-<s>-grid.csv``):
``load`` (one number per loading), ``normal_kgf``, ``x_cm``, ``y_cm``,
``shear_kgf``, ``ch1`` .. ``ch6`` (raw ADC codes).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from orac.instruments import calibration_cli
from orac.protocol.errors import CalibrationError as CalibrationError

G_M_S2 = 9.80665
PLATE_LSB_V = 10.0 / 2**23  # the stretcher node's ADC (stretcher.toml 0x2102:7)
CODE_MAX = 2**23 - 1
CODE_MIN = -(2**23)
CHANNELS = 6
COLUMNS = ("Cf", "Cx", "Cy", "Cs")
MIN_LOADS_PER_SET = 6  # four unknowns per set plus the shared offset, and at least one degree of freedom
CONDITION_WARN = 50.0  # 1-norm condition of the column-scaled C^T C above which a column is "poorly conditioned"
CONDITION_MAX = 1e8  # the node refuses a set above this (stretcher_lsq.h SL_CONDITION_MAX)
COSINE_WARN = 0.9


@dataclass
class CoefficientSet:
    name: str  # "push" or "pull"
    c: np.ndarray  # (6, 4), SI
    residual_rms_v: np.ndarray  # (6,) per channel
    cosines: np.ndarray  # (4, 4) column orthogonality (Tables 3.4/3.5)
    condition: float
    loads: int


@dataclass
class StretcherCalibration:
    push: CoefficientSet
    pull: CoefficientSet
    offsets_v: np.ndarray
    warnings: list[str] = field(default_factory=list)

    def parameters(self) -> dict[str, float]:
        """The node's parameter keys (src/orac/protocol/nodes/stretcher.toml 0x2100-0x2102) and values."""
        out: dict[str, float] = {}
        for s in (self.push, self.pull):
            for j in range(CHANNELS):
                for k, col in enumerate(("cf", "cx", "cy", "cs")):
                    out[f"{s.name}_{col}_ch{j + 1}"] = float(s.c[j, k])
        for j in range(CHANNELS):
            out[f"offset_ch{j + 1}"] = float(self.offsets_v[j])
        return out


def column_cosines(c: np.ndarray) -> np.ndarray:
    n = c / np.linalg.norm(c, axis=0, keepdims=True)
    out: np.ndarray = n.T @ n
    return out


def scaled_condition(c: np.ndarray) -> float:
    """1-norm condition number of the column-scaled normal matrix, as the node computes it."""
    norms = np.linalg.norm(c, axis=0)
    if np.any(norms == 0):
        return float("inf")
    g = column_cosines(c)
    try:
        return float(np.linalg.norm(g, 1) * np.linalg.norm(np.linalg.inv(g), 1))
    except np.linalg.LinAlgError:
        return float("inf")


def fit(record: dict[str, np.ndarray], lsb_v: float = PLATE_LSB_V,
        progress: Callable[[str], None] | None = None) -> StretcherCalibration:
    say = progress or (lambda _m: None)
    for need in ("load", "normal_kgf", "x_cm", "y_cm", "shear_kgf", *(f"ch{j + 1}" for j in range(CHANNELS))):
        if need not in record:
            raise CalibrationError(f"column {need!r} missing from the grid record")
    codes = np.column_stack([record[f"ch{j + 1}"] for j in range(CHANNELS)])
    rails = int(np.sum((codes >= CODE_MAX) | (codes <= CODE_MIN)))
    if rails:
        raise CalibrationError(f"{rails} readings at the ADC rail: a half-bridge is disconnected or overloaded")
    load_id = record["load"].astype(int)
    ids = list(dict.fromkeys(load_id.tolist()))
    say(f"averaging {codes.shape[0]} readings into {len(ids)} loadings")
    rows: list[tuple[float, float, float, float]] = []
    volts: list[np.ndarray] = []
    for lv in ids:
        sel = load_id == lv
        f = float(record["normal_kgf"][sel].mean()) * G_M_S2
        x = float(record["x_cm"][sel].mean()) / 100.0
        y = float(record["y_cm"][sel].mean()) / 100.0
        s = float(record["shear_kgf"][sel].mean()) * G_M_S2
        rows.append((f, f * x, f * y, s))
        volts.append(codes[sel].mean(axis=0) * lsb_v)
    u = np.array(rows)
    v = np.array(volts)
    pull = (u[:, 0] < 0) | ((u[:, 0] == 0) & (u[:, 3] < 0))
    push = ~pull
    for name, sel in (("push", push), ("pull", pull)):
        if int(sel.sum()) < MIN_LOADS_PER_SET:
            raise CalibrationError(f"only {int(sel.sum())} {name} loading(s); at least {MIN_LOADS_PER_SET} are needed "
                                   "(grid points of both senses and shear of both senses)")
    # one design for both sets and the shared offsets: [push u | pull u | 1]
    design = np.zeros((u.shape[0], 9))
    design[push, 0:4] = u[push]
    design[pull, 4:8] = u[pull]
    design[:, 8] = 1.0
    say("least squares for each channel (eq. 3.16, with an offset column)")
    rank = np.linalg.matrix_rank(design / np.maximum(np.abs(design).max(axis=0), 1e-300))
    if rank < design.shape[1]:
        raise CalibrationError(f"the loadings do not determine the coefficients (rank {rank} of {design.shape[1]}): "
                               "each set needs normal loads at several x and y and a shear load")
    coef, *_ = np.linalg.lstsq(design, v, rcond=None)  # (9, 6)
    fitted = design @ coef
    resid = v - fitted
    offsets = coef[8]
    sets: list[CoefficientSet] = []
    for name, sel, cols in (("push", push, slice(0, 4)), ("pull", pull, slice(4, 8))):
        c = coef[cols].T  # (6, 4)
        cond = scaled_condition(c)
        rms = np.sqrt(np.mean(resid[sel] ** 2, axis=0))
        sets.append(CoefficientSet(name, c, rms, column_cosines(c), cond, int(sel.sum())))
        say(f"{name}: {int(sel.sum())} loadings, condition {cond:.3g}, worst channel residual {rms.max() * 1e3:.3f} mV")
    cal = StretcherCalibration(sets[0], sets[1], offsets)
    for cs in sets:
        if not np.isfinite(cs.condition) or cs.condition > CONDITION_MAX:
            raise CalibrationError(f"the {cs.name} coefficient matrix is singular (condition {cs.condition:.3g}): "
                                   "the node would refuse it; check that every channel is connected")
        if cs.condition > CONDITION_WARN:
            cal.warnings.append(f"{cs.name} set poorly conditioned (condition {cs.condition:.3g} > {CONDITION_WARN:g})")
        for a in range(4):
            for b in range(a + 1, 4):
                if abs(cs.cosines[a, b]) > COSINE_WARN:
                    cal.warnings.append(f"{cs.name}: columns {COLUMNS[a]} and {COLUMNS[b]} are nearly parallel "
                                        f"(cos = {cs.cosines[a, b]:+.3f}): the plate barely tells those loads apart")
    return cal


def report_text(cal: StretcherCalibration, source: str) -> str:
    lines = ["# Stretcher (foot plate) calibration", "", f"record: {source}", "",
             "V_j = F C_fj + F x C_xj + F y C_yj + S C_sj + o_j (eq. 3.12); F, S in N; x, y in m", ""]
    for s in (cal.push, cal.pull):
        lines += [f"## {s.name} set ({s.loads} loadings), condition {s.condition:.3g}", "",
                  "| channel | Cf V/N | Cx V/(N m) | Cy V/(N m) | Cs V/N | residual mV |",
                  "| ---: | ---: | ---: | ---: | ---: | ---: |"]
        for j in range(CHANNELS):
            lines.append(f"| {j + 1} | " + " | ".join(f"{x:+.4e}" for x in s.c[j])
                         + f" | {s.residual_rms_v[j] * 1e3:.3f} |")
        lines += ["", "column orthogonality (cosine of the angle between columns; Tables 3.4/3.5):", "",
                  "| | " + " | ".join(COLUMNS) + " |", "| --- |" + " ---: |" * 4]
        for a in range(4):
            lines.append(f"| {COLUMNS[a]} | " + " | ".join(f"{s.cosines[a, b]:+.3f}" for b in range(4)) + " |")
        lines.append("")
    lines.append("offsets (V): " + ", ".join(f"{o:+.5f}" for o in cal.offsets_v))
    if cal.warnings:
        lines += ["", "WARNINGS:"] + [f"- {w}" for w in cal.warnings]
    return "\n".join(lines) + "\n"


def plot(cal: StretcherCalibration, record: dict[str, np.ndarray], path: Path, lsb_v: float = PLATE_LSB_V) -> None:
    import matplotlib  # optional: the plot only (orac[sim]); the fit runs without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the Agg backend is chosen

    f = record["normal_kgf"] * G_M_S2
    u = np.column_stack([f, f * record["x_cm"] / 100, f * record["y_cm"] / 100, record["shear_kgf"] * G_M_S2])
    pull = (u[:, 0] < 0) | ((u[:, 0] == 0) & (u[:, 3] < 0))
    fig, axes = plt.subplots(2, 3, figsize=(11, 7))
    for j, ax in enumerate(axes.flat):
        v = record[f"ch{j + 1}"] * lsb_v
        model = np.where(pull, u @ cal.pull.c[j], u @ cal.push.c[j]) + cal.offsets_v[j]
        ax.plot(model[~pull], v[~pull], ".", ms=2, label="push")
        ax.plot(model[pull], v[pull], ".", ms=2, label="pull")
        lim = [min(model.min(), v.min()), max(model.max(), v.max())]
        ax.plot(lim, lim, "k-", lw=0.5)
        ax.set_title(f"channel {j + 1}")
        ax.set_xlabel("fitted V")
        ax.set_ylabel("measured V")
    axes.flat[0].legend()
    fig.suptitle("Foot plate calibration (eq. 3.12, 3.16)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    p = calibration_cli.parser("stretcher", __doc__ or "",
                               "grid record CSV (e.g. runs/sim/calibration/stretcher-1-grid.csv)",
                               "write the coefficients to the node over SDO and store them")
    p.add_argument("--lsb", type=float, default=PLATE_LSB_V, help="ADC volts per code (default: 10 V/2^23)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    say = calibration_cli.sayer("stretcher")
    try:
        say(f"reading {args.record}")
        record = read_record_any(args.record)
        cal = fit(record, args.lsb, say)
    except CalibrationError as exc:
        return calibration_cli.error("stretcher", exc)
    return calibration_cli.finish(
        "stretcher", args, say, report=report_text(cal, str(args.record)), calibration=cal.parameters(),
        plot=lambda path: plot(cal, record, path, args.lsb), parameters=cal.parameters(),
        summary={"push_condition": cal.push.condition, "pull_condition": cal.pull.condition,
                 "push_residual_rms_v": cal.push.residual_rms_v.tolist(),
                 "pull_residual_rms_v": cal.pull.residual_rms_v.tolist(), "warnings": cal.warnings},
    )  # fmt: skip


def read_record_any(path: Path) -> dict[str, np.ndarray]:
    """A grid record (read_record checks oarlock columns, so read the CSV here)."""
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    except OSError as exc:
        raise CalibrationError(f"{path}: cannot read the calibration record: {exc.strerror}") from None
    if len(lines) < 2:
        raise CalibrationError(f"{path}: no data rows")
    header = [h.strip() for h in lines[0].split(",")]
    try:
        rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    except ValueError as exc:
        raise CalibrationError(f"{path}: a value is not a number ({exc})") from None
    if rows.ndim != 2 or rows.shape[1] != len(header):
        raise CalibrationError(f"{path}: rows do not all have {len(header)} fields")
    return {h: rows[:, i] for i, h in enumerate(header)}



if __name__ == "__main__":
    sys.exit(main())
