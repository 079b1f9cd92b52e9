"""``orac calibrate oarlock``: fit the oarlock bridge's quadratic calibration from a hung-mass record.

The procedure is the thesis's (Williams 2001, 2.5): the oar lies on a pin with
its handle clamped, masses are hung near the blade on a hanger (0.7 kg up to
27.7 kg), the bridge is read for about 10 s at each level, loading and then
unloading. Moments about the clamped handle give the lock force as
``lever_ratio`` times the hung weight, with

    lever_ratio = (oar_length - hang_from_tip) / inboard

(about 3 for a scull: "almost exactly three times that suspended"). The
calibration V = C0 + C1 f + C2 f^2 (eq. 2.1) is fitted by least squares to
the mean bridge voltage of each level; the tool reports the residual of each
level, the hysteresis (unloading minus loading at the same mass), the
repeatability and the noise, refuses records it cannot fit (fewer than four
levels, a response that does not rise with force, a bridge at a rail), writes
a short report with a plot, and optionally writes C0, C1, C2 and the
calibrated range to the node over SDO and stores them (0x1010).

Record format (CSV, '#' comment lines; what ``orac sim`` writes in
``calibration/oarlock-<o>-rig.csv``): columns ``level`` (one number per hung
mass, in the order they were hung), ``mass_kg``, ``bridge_code`` (raw ADC),
optionally ``t_s`` and ``lock_force_n`` (checked against the geometry).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from orac.instruments import calibration_cli
from orac.protocol.errors import CalibrationError as CalibrationError

G_M_S2 = 9.80665
BRIDGE_LSB_V = 2.5 / 2**23  # the oarlock node's ADC (oarlock.toml 0x2100:5)
CODE_MAX = 2**23 - 1
CODE_MIN = -(2**23)
MIN_LEVELS = 4  # three coefficients and at least one degree of freedom for the residual


@dataclass
class Level:
    index: int
    mass_kg: float
    force_n: float
    mean_v: float
    sd_v: float
    samples: int
    loading: bool  # hung on the way up (False: on the way down)


@dataclass
class OarlockCalibration:
    c0_v: float
    c1_v_per_n: float
    c2_v_per_n2: float
    calibrated_force_max_n: float
    lever_ratio: float
    levels: list[Level] = field(default_factory=list)
    residual_rms_n: float = 0.0
    residual_max_n: float = 0.0
    hysteresis_max_n: float = 0.0
    hysteresis_pct_fs: float = 0.0
    repeatability_n: float = 0.0
    noise_n: float = 0.0
    nonlinearity_pct_at_max: float = 0.0
    warnings: list[str] = field(default_factory=list)

    def parameters(self) -> dict[str, float]:
        """The node's parameter keys (src/orac/protocol/nodes/oarlock.toml 0x2100) and values."""
        return {"c0": self.c0_v, "c1": self.c1_v_per_n, "c2": self.c2_v_per_n2,
                "calibrated_force_max": self.calibrated_force_max_n}

    def force(self, volts: np.ndarray) -> np.ndarray:
        """Pin force from volts by the positive root (eq. 2.3), rationalised as on the node."""
        dv = np.asarray(volts, dtype=float) - self.c0_v
        disc = self.c1_v_per_n**2 + 4 * self.c2_v_per_n2 * dv
        out: np.ndarray = 2 * dv / (self.c1_v_per_n + np.sqrt(np.maximum(disc, 0.0)))
        return np.where(disc >= 0, out, np.nan)


def read_record(path: Path) -> dict[str, np.ndarray]:
    """Columns of a calibration CSV ('#' comment lines skipped)."""
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    except OSError as exc:
        raise CalibrationError(f"{path}: cannot read the calibration record: {exc.strerror}") from None
    if len(lines) < 2:
        raise CalibrationError(f"{path}: no data rows (a header and one row per reading are needed)")
    header = [h.strip() for h in lines[0].split(",")]
    for need in ("level", "mass_kg", "bridge_code"):
        if need not in header:
            raise CalibrationError(f"{path}: column {need!r} missing (have {', '.join(header)})")
    try:
        rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    except ValueError as exc:
        raise CalibrationError(f"{path}: a value is not a number ({exc})") from None
    if rows.ndim != 2 or rows.shape[1] != len(header):
        raise CalibrationError(f"{path}: rows do not all have {len(header)} fields")
    return {h: rows[:, i] for i, h in enumerate(header)}


def lever_ratio_from_geometry(oar_length_m: float, inboard_m: float, hang_from_tip_m: float = 0.25) -> float:
    """Lock force per hung weight with the handle clamped: moments about the handle (thesis 2.5)."""
    if not (oar_length_m > 0 and 0 < inboard_m < oar_length_m and 0 <= hang_from_tip_m < oar_length_m - inboard_m):
        raise CalibrationError(f"oar geometry impossible: length {oar_length_m} m, inboard {inboard_m} m, "
                               f"mass hung {hang_from_tip_m} m from the tip")
    return (oar_length_m - hang_from_tip_m) / inboard_m


def fit(record: dict[str, np.ndarray], lever_ratio: float, lsb_v: float = BRIDGE_LSB_V, settle_s: float = 0.0,
        progress: Callable[[str], None] | None = None) -> OarlockCalibration:
    """Fit eq. 2.1 to the record's level means; raise CalibrationError when it cannot be done."""
    say = progress or (lambda _m: None)
    if not lever_ratio > 0:
        raise CalibrationError(f"lever ratio must be positive, got {lever_ratio}")
    code = record["bridge_code"]
    level_id = record["level"].astype(int)
    t = record.get("t_s")
    rails = int(np.sum((code >= CODE_MAX) | (code <= CODE_MIN)))
    if rails:
        raise CalibrationError(f"{rails} readings at the ADC rail: the bridge is disconnected or overloaded; "
                               "check the wiring and the amplifier gain, then record again")
    order = list(dict.fromkeys(level_id.tolist()))  # in the order hung
    levels: list[Level] = []
    peak_mass = -np.inf
    for n, lv in enumerate(order):
        sel = level_id == lv
        if t is not None and settle_s > 0:
            ts = t[sel]
            sel = sel & (t >= ts.min() + settle_s)  # let the hanger's oscillation die away (2.5)
        masses = np.unique(record["mass_kg"][level_id == lv])
        if masses.size != 1:
            raise CalibrationError(f"level {lv} has several masses ({masses.tolist()}): one mass per level")
        mass = float(masses[0])
        volts = code[sel] * lsb_v
        if volts.size < 2:
            raise CalibrationError(f"level {lv}: fewer than 2 readings after {settle_s:g} s settling")
        loading = mass >= peak_mass
        peak_mass = max(peak_mass, mass)
        levels.append(Level(int(lv), mass, mass * G_M_S2 * lever_ratio, float(volts.mean()), float(volts.std(ddof=1)),
                            int(volts.size), loading))
        say(f"level {n + 1}/{len(order)}: {mass:6.2f} kg, lock force {levels[-1].force_n:7.1f} N, "
            f"{levels[-1].mean_v:.6f} V ({volts.size} readings)")
    forces = np.array([lv.force_n for lv in levels])
    volts_mean = np.array([lv.mean_v for lv in levels])
    distinct = np.unique(np.round(forces, 6))
    if distinct.size < MIN_LEVELS:
        raise CalibrationError(f"only {distinct.size} distinct load level(s); at least {MIN_LEVELS} are needed to fit "
                               "C0, C1, C2 and check the fit (hang more masses)")
    # the response must rise with force: compare the mean voltage at successive distinct forces
    by_force = np.array([volts_mean[np.isclose(forces, f)].mean() for f in distinct])
    noise_v = float(np.median([lv.sd_v for lv in levels]))
    steps = np.diff(by_force)
    falling = np.flatnonzero(steps <= -3 * noise_v / np.sqrt(max(min(lv.samples for lv in levels), 1)))
    if falling.size:
        f_at = distinct[falling[0] + 1]
        raise CalibrationError(f"non-monotonic response: the bridge voltage falls at {f_at:.0f} N "
                               f"({by_force[falling[0]]:.6f} V -> {by_force[falling[0] + 1]:.6f} V); "
                               "a slipping clamp, a mis-numbered level or a damaged gauge")
    say(f"fitting V = C0 + C1 f + C2 f^2 to {len(levels)} level means")
    design = np.column_stack([np.ones_like(forces), forces, forces**2])
    coef, *_ = np.linalg.lstsq(design, volts_mean, rcond=None)
    c0, c1, c2 = (float(c) for c in coef)
    fmax = float(forces.max())
    if not (c1 > 0 and c1 + 2 * c2 * fmax > 0):
        raise CalibrationError(f"the fitted response does not rise over 0-{fmax:.0f} N (C1 = {c1:.4g} V/N, "
                               f"dV/df at the top = {c1 + 2 * c2 * fmax:.4g} V/N): the positive root would be wrong")
    cal = OarlockCalibration(c0, c1, c2, fmax, lever_ratio, levels)
    f_fit = cal.force(volts_mean)
    resid = f_fit - forces
    cal.residual_rms_n = float(np.sqrt(np.mean(resid**2)))
    cal.residual_max_n = float(np.max(np.abs(resid)))
    # hysteresis: the same mass on the way up and on the way down (thesis Fig. 2.14)
    diffs: list[float] = []
    for mass in np.unique([lv.mass_kg for lv in levels]):
        up = [lv.mean_v for lv in levels if lv.mass_kg == mass and lv.loading]
        down = [lv.mean_v for lv in levels if lv.mass_kg == mass and not lv.loading]
        if up and down:
            diffs.append((np.mean(down) - np.mean(up)) / (c1 + 2 * c2 * mass * G_M_S2 * lever_ratio))
    if diffs:
        cal.hysteresis_max_n = float(np.max(np.abs(diffs)))
        cal.hysteresis_pct_fs = 100.0 * cal.hysteresis_max_n / fmax
        # each difference holds two visits' independent errors: their spread / sqrt(2) is one visit's
        cal.repeatability_n = float(np.sqrt(np.mean(np.square(diffs)) / 2))
    else:
        cal.warnings.append("no mass was hung both loading and unloading: hysteresis and repeatability unknown")
    cal.noise_n = noise_v / c1
    cal.nonlinearity_pct_at_max = 100.0 * abs(c2 * fmax**2) / (c1 * fmax)
    if cal.residual_max_n > 0.01 * fmax:
        cal.warnings.append(f"a level misses the fit by {cal.residual_max_n:.1f} N (> 1 % of the calibrated range)")
    if cal.hysteresis_pct_fs > 1.0:
        cal.warnings.append(f"hysteresis {cal.hysteresis_pct_fs:.2f} % of the calibrated range: check the clamp")
    if "lock_force_n" in record:
        recorded = np.array([record["lock_force_n"][level_id == lv.index].mean() for lv in levels])
        worst = float(np.max(np.abs(recorded / forces - 1)))
        if worst > 0.005:
            cal.warnings.append(f"the record's lock_force_n differs from mass x g x lever ratio by {100 * worst:.1f} % "
                                "check the oar geometry")
    return cal


def report_text(cal: OarlockCalibration, source: str) -> str:
    lines = [
        "# Oarlock calibration",
        "",
        f"record: {source}",
        f"lever ratio: {cal.lever_ratio:.4f} (lock force per hung weight)",
        "",
        "V = C0 + C1 f + C2 f^2 (thesis eq. 2.1), f = pin force in N:",
        f"  C0 = {cal.c0_v:.6e} V",
        f"  C1 = {cal.c1_v_per_n:.6e} V/N",
        f"  C2 = {cal.c2_v_per_n2:.6e} V/N^2",
        f"  calibrated range 0 - {cal.calibrated_force_max_n:.1f} N; non-linearity at the top "
        f"{cal.nonlinearity_pct_at_max:.2f} % of reading",
        "",
        f"residual of the level means: rms {cal.residual_rms_n:.3f} N, max {cal.residual_max_n:.3f} N",
        f"hysteresis (unloading - loading): max {cal.hysteresis_max_n:.3f} N ({cal.hysteresis_pct_fs:.3f} % of range)",
        f"repeatability (one visit of a level): {cal.repeatability_n:.3f} N",
        f"noise of one reading: {cal.noise_n:.3f} N",
        "",
        "| level | mass kg | force N | mean V | fit error N | up/down |",
        "| ---: | ---: | ---: | ---: | ---: | :---: |",
    ]
    fitted = cal.force(np.array([lv.mean_v for lv in cal.levels]))
    for lv, f in zip(cal.levels, fitted, strict=True):
        lines.append(f"| {lv.index} | {lv.mass_kg:.2f} | {lv.force_n:.1f} | {lv.mean_v:.6f} | {f - lv.force_n:+.3f} | "
                     f"{'up' if lv.loading else 'down'} |")
    if cal.warnings:
        lines += ["", "WARNINGS:"] + [f"- {w}" for w in cal.warnings]
    return "\n".join(lines) + "\n"


def plot(cal: OarlockCalibration, path: Path) -> None:
    import matplotlib  # optional: the plot only (orac[sim]); the fit runs without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the Agg backend is chosen

    forces = np.array([lv.force_n for lv in cal.levels])
    volts = np.array([lv.mean_v for lv in cal.levels])
    up = np.array([lv.loading for lv in cal.levels])
    f = np.linspace(0, cal.calibrated_force_max_n * 1.05, 200)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax1.plot(f, cal.c0_v + cal.c1_v_per_n * f + cal.c2_v_per_n2 * f**2, "k-", label="fit V = C0 + C1 f + C2 f²")
    ax1.plot(forces[up], volts[up], "o", label="loading")
    ax1.plot(forces[~up], volts[~up], "s", mfc="none", label="unloading")
    ax1.set_ylabel("bridge voltage (V)")
    ax1.legend()
    ax1.set_title("Oarlock calibration (thesis 2.5)")
    err = cal.force(volts) - forces
    ax2.axhline(0, color="k", lw=0.5)
    ax2.plot(forces[up], err[up], "o")
    ax2.plot(forces[~up], err[~up], "s", mfc="none")
    ax2.set_xlabel("lock force (N)")
    ax2.set_ylabel("fit error (N)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    p = calibration_cli.parser("oarlock", __doc__ or "",
                               "calibration record CSV (e.g. runs/sim/calibration/oarlock-1-rig.csv)",
                               "write the calibration to the node over SDO and store it")
    g = p.add_argument_group("oar geometry (thesis 2.5: lock force = lever ratio x hung weight)")
    g.add_argument("--oar-length", type=float, help="overall oar length, m")
    g.add_argument("--inboard", type=float, help="handle end to the oarlock pin, m")
    g.add_argument("--hang-from-tip", type=float, default=0.25, help="hanger from the blade tip, m (default 0.25)")
    g.add_argument("--lever-ratio", type=float, help="give the ratio directly instead of the geometry")
    p.add_argument("--lsb", type=float, default=BRIDGE_LSB_V, help="ADC volts per code (default: 2.5 V/2^23)")
    p.add_argument("--settle", type=float, default=0.0, help="seconds skipped at the start of each level")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    say = calibration_cli.sayer("oarlock")
    try:
        if args.lever_ratio is not None:
            ratio = float(args.lever_ratio)
        elif args.oar_length is not None and args.inboard is not None:
            ratio = lever_ratio_from_geometry(args.oar_length, args.inboard, args.hang_from_tip)
        else:
            raise CalibrationError("give the oar geometry (--oar-length and --inboard) or --lever-ratio")
        say(f"reading {args.record}")
        record = read_record(args.record)
        cal = fit(record, ratio, args.lsb, args.settle, say)
    except CalibrationError as exc:
        return calibration_cli.error("oarlock", exc)
    return calibration_cli.finish(
        "oarlock", args, say, report=report_text(cal, str(args.record)),
        calibration={**cal.parameters(), "levels": [asdict(lv) for lv in cal.levels]},
        plot=lambda path: plot(cal, path), parameters=cal.parameters(),
        summary={**cal.parameters(), "residual_rms_n": cal.residual_rms_n, "hysteresis_max_n": cal.hysteresis_max_n,
                 "repeatability_n": cal.repeatability_n, "noise_n": cal.noise_n, "warnings": cal.warnings},
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
