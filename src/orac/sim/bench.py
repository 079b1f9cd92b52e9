"""Benchmark: how many times faster than real time scenarios are generated (``make bench``).

Figures, not a pass/fail test: each boat is simulated and written to a temporary
directory, and the real-time factor (simulated seconds / wall seconds) is printed
beside the single's, measured in the same run.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from orac.sim.scenario import simulate, write_session


def measure(boat: str, seconds: float = 30.0) -> tuple[float, float, int]:
    """(real-time factor of simulation, real-time factor including writing, nodes)."""
    t0 = time.perf_counter()
    session = simulate("steady", boat, seconds=seconds, calibration=False)
    t1 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        write_session(Path(tmp), session)
    t2 = time.perf_counter()
    return seconds / (t1 - t0), seconds / (t2 - t0), len(session.manifest.nodes)


def main() -> None:
    seconds = 30.0
    print(f"sim bench: steady 34 spm, {seconds:g} s at 100 Hz (warm-up included in the cost)")
    results = {boat: measure(boat, seconds) for boat in ("1x", "4x", "8+")}
    base_all = results["1x"][1]
    print(f"{'boat':5s} {'nodes':>5s} {'x real time (sim)':>18s} {'x real time (+write)':>21s} {'vs 1x':>6s}")
    for boat, (rt_sim, rt_all, nodes) in results.items():
        print(f"{boat:5s} {nodes:5d} {rt_sim:18.1f} {rt_all:21.1f} {rt_all / base_all:6.2f}")


if __name__ == "__main__":
    main()
