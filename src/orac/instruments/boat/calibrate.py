"""``orac calibrate boat``: the boat node's calibration (impeller constant, accelerometer at rest).

Impeller (thesis eq. 5.33, distance = c x pulses): row a measured course in
still water and divide its length by the pulses counted,
``c = course_m / pulses``. The impeller sits in the hull's boundary layer and
misses pulses, so c is larger than the blade pitch suggests (the simulator's
impeller reads 3 % low and misses 1 % of pulses: c = 0.1146 m, not 0.11).

Accelerometer (the static tilt): with the boat at rest and level (on the
water, crew still), record the node's raw codes for ~10 s. The mean specific
force is gravity seen through the mount: tilt = atan2(mean f_x, mean f_z)
(this also absorbs the x axis's offset, which at rest is indistinguishable
from a tilt and has the same effect on the surge output). Written as
``mounting_tilt`` with ``tilt_time_constant = 0`` (fixed tilt), which is
better than the node's running estimate for short sessions: that one needs
about 20 s of rowing to settle and wanders by ~0.005 m/s^2 meanwhile.

    orac calibrate boat --course-m 2000 --pulses 17453
    orac calibrate boat --rest rest.csv            (columns acc_x, acc_y, acc_z: raw codes)
    orac calibrate boat --sim SIM_DIR              (both, from a simulated session's course and rest records)

Prints the node parameters as TOML (``[nodes.parameters]`` keys of boat.toml).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

from orac.instruments.records import read_columns

ACC_LSB = 8 * 9.80665 / 65536


def impeller_constant(course_m: float, pulses: int) -> float:
    if course_m <= 0 or pulses <= 0:
        raise ValueError("the course length and the pulse count must be positive")
    return course_m / pulses


def rest_tilt(acc_codes: np.ndarray, lsb: float = ACC_LSB) -> float:
    """Mounting tilt (rad, bow up) from raw codes (N x 3) recorded at rest, level."""
    f = np.asarray(acc_codes, dtype=float) * lsb
    if f.ndim != 2 or f.shape[1] != 3 or len(f) < 10:
        raise ValueError("need at least 10 rows of x, y, z codes")
    spread = float(np.max(np.std(f, axis=0)))
    if spread > 0.2:
        raise ValueError(f"the boat was not at rest: specific force varies by {spread:.2f} m/s^2 (sd)")
    return float(math.atan2(float(np.mean(f[:, 0])), float(np.mean(f[:, 2]))))


REST_NOT_OBSERVABLE = ("the difference between the boat's trim at rest and under way (crew position, squat: "
                       "~0.2 deg is g sin 0.2 deg = 0.034 m/s^2 of surge bias), which the fusion's bias state learns "
                       "against the impeller (src/orac/gateway/fusion.py initial_bias_sd); an x-axis offset, "
                       "indistinguishable from a tilt at rest and absorbed by it (the same effect on the surge output)")


def rest_report(acc_codes: np.ndarray, lsb: float = ACC_LSB) -> dict[str, float | str]:
    """The rest calibration with its residual: the tilt, its standard error from the sensor noise over the
    record (the mean's sd, as a tilt), the spread of the specific force, and what a rest cannot observe."""
    tilt = rest_tilt(acc_codes, lsb)
    f = np.asarray(acc_codes, dtype=float) * lsb
    g = float(np.linalg.norm(f.mean(axis=0)))
    se = float(np.std(f[:, 0]) / math.sqrt(len(f)) / max(g, 1e-9))
    return {"mounting_tilt": tilt, "mounting_tilt_deg": math.degrees(tilt),
            "tilt_standard_error_deg": math.degrees(se), "surge_bias_standard_error_m_s2": se * g,
            "specific_force_spread_m_s2": float(np.max(np.std(f, axis=0))), "samples": len(f),
            "not_observable": REST_NOT_OBSERVABLE}


def from_sim(sim_dir: Path, instance: int = 1) -> dict[str, float | int]:
    """Both calibrations from a simulated session's records of them (``calibration/boat-<n>-course.csv``: pulses
    over a surveyed course in still water; ``calibration/boat-<n>-rest.csv``: 10 s at rest on the water)."""
    course = read_columns(sim_dir / "calibration" / f"boat-{instance}-course.csv", ("course_m", "pulses"))
    rest = read_columns(sim_dir / "calibration" / f"boat-{instance}-rest.csv", ("acc_x", "acc_y", "acc_z"))
    return {"impeller_constant": impeller_constant(float(course["course_m"][0]), int(course["pulses"][0])),
            "mounting_tilt": rest_tilt(np.column_stack([rest[f"acc_{a}"] for a in "xyz"])), "tilt_time_constant": 0.0}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac calibrate boat", description=__doc__.split("\n\n")[0])
    parser.add_argument("--course-m", type=float, help="length of the measured course rowed, m")
    parser.add_argument("--pulses", type=int, help="impeller pulses counted over it")
    parser.add_argument("--rest", type=Path, help="CSV of raw accelerometer codes at rest (acc_x, acc_y, acc_z)")
    parser.add_argument("--sim", type=Path, help="a simulated session directory (still water)")
    args = parser.parse_args(argv)
    out: dict[str, float | int] = {}
    try:
        if args.sim is not None:
            out.update(from_sim(args.sim))
        if args.course_m is not None or args.pulses is not None:
            if args.course_m is None or args.pulses is None:
                raise ValueError("--course-m and --pulses go together")
            out["impeller_constant"] = impeller_constant(args.course_m, args.pulses)
        if args.rest is not None:
            with open(args.rest, newline="") as f:
                rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
            codes = np.array([[int(r["acc_x"]), int(r["acc_y"]), int(r["acc_z"])] for r in rows])
            rep = rest_report(codes)
            out["mounting_tilt"] = float(rep["mounting_tilt"])
            out["tilt_time_constant"] = 0.0
            print(f"# rest: tilt {float(rep['mounting_tilt_deg']):.3f} deg from {rep['samples']} samples, residual "
                  f"(standard error) {float(rep['tilt_standard_error_deg']):.4f} deg = "
                  f"{float(rep['surge_bias_standard_error_m_s2']):.4f} m/s^2 of surge bias; spread "
                  f"{float(rep['specific_force_spread_m_s2']):.3f} m/s^2; not observable: {rep['not_observable']}")
    except (ValueError, KeyError, OSError) as exc:
        print(f"orac calibrate boat: {exc}", file=sys.stderr)
        return 1
    if not out:
        parser.print_usage(sys.stderr)
        print("orac calibrate boat: give --course-m/--pulses, --rest or --sim", file=sys.stderr)
        return 2
    print("# boat node parameters (src/orac/protocol/nodes/boat.toml 0x2100)")
    for k, v in out.items():
        print(f"{k} = {v!r}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
