"""Seat differentiator: cost of each gain mode, and accuracy by encoder resolution and smoother lag.

Cost: ``orac-seat-filter --benchmark`` (the node's C filter, host build) in the
full-covariance mode (double, ~450 multiply-adds) and the steady-state-gain
mode (float, ~30); the full mode is the baseline. Accuracy: the node's filter
(its numpy reference) on the simulated rower at 34 spm, velocity and
acceleration RMS error against truth, for encoder scales 0.1, 0.05 and 0.025 mm
and smoother lag 0 (filtered) or 1 (one-step fixed-lag smoothed, 10 ms late);
the baseline is the lag-0 filter at 0.1 mm (the skeleton's node).
"""

from __future__ import annotations

import argparse
import subprocess
import sys

import numpy as np

from orac.instruments.seat import reference as kd
from orac.repo import HOST_BIN, ROOT
from orac.sim.scenario import simulate

TOOL = HOST_BIN / "orac-seat-filter"


def cost() -> None:
    if not TOOL.exists():
        print(f"  cost: {TOOL} not built (cmake --build build/host)")
        return
    ns = {}
    for mode in (0, 1):
        r = subprocess.run([str(TOOL), "--omega", "4", "--zeta", "1e-4", "--q", "1e6", "--r", "8.3e-10", "--dt", "0.01",
                            "--steady", str(mode), "--lag", "1", "--benchmark", "1000000"],
                           capture_output=True, text=True, check=True)
        ns[mode] = float(r.stdout.splitlines()[0].split(",")[1])
    print(f"  kd_update, full covariance (double)    {ns[0]:8.1f} ns/update   (baseline)")
    print(f"  kd_update, steady-state gain (float)   {ns[1]:8.1f} ns/update   x{ns[1] / ns[0]:.2f} of the full mode")
    print("  (host, UBSan debug build; on a Cortex-M4F at 168 MHz the full mode's ~450 soft-double\n"
          "   multiply-adds take ~0.3 ms, the steady-state mode's ~30 FPU multiply-adds ~1 us)")


def accuracy() -> None:
    sys.path.insert(0, str(ROOT))
    s = simulate("single-steady", "1x", 40.0, 34.0, 100.0, 1, 1e-4, calibration=False)
    pos, vel, acc = (np.asarray(s.truth[f"seat1_{k}"].values) for k in ("position_m", "velocity_m_s", "accel_m_s2"))
    base: float | None = None
    print("  encoder   lag     velocity RMS   acceleration RMS")
    for scale in (1e-4, 5e-5, 2.5e-5):
        z = (np.floor(pos / scale) + 0.5) * scale
        for lag in (0, 1):
            out = (kd.run(z, 4.0, 1e-4, 1e6, scale**2 / 12, 0.01) if lag == 0
                   else kd.run_lagged(z, 4.0, 1e-4, 1e6, scale**2 / 12, 0.01))
            k = np.arange(200 + lag, len(z))
            ev = float(np.sqrt(np.mean((out[k, 1] - vel[k - lag]) ** 2)))
            ea = float(np.sqrt(np.mean((out[k, 2] - acc[k - lag]) ** 2)))
            base = ea if base is None else base
            print(f"  {scale * 1e3:5.3f} mm  {lag * 10:2d} ms  {ev:9.4f} m/s   {ea:8.3f} m/s^2  x{ea / base:.2f}")


def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(prog="orac bench seat", description="seat differentiator: cost of each gain mode and "
                            "accuracy on the simulated rower against encoder scale and smoother lag").parse_args(argv)
    print("seat differentiator: cost of each gain mode")
    cost()
    print("seat differentiator: accuracy on the simulated rower (34 spm), baseline 0.1 mm, lag 0")
    accuracy()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
