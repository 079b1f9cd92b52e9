"""The seat node's C Kalman differentiator against its numpy reference and against truth.

The C filter runs through the host tool ``orac-seat-filter`` (the same estimator
source as the node). Tolerance against numpy: both run the same double-precision
algorithm, so differences are rounding only; 1e-9 relative to the signal scale
is orders above the 3e-13 observed and orders below anything physical.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from orac.instruments.seat import reference as reference

TOOL = Path(__file__).resolve().parents[2] / "build" / "host" / "bin" / "orac-seat-filter"
DT = 0.01


def c_filter(z: np.ndarray, omega: float, zeta: float, q: float, r: float, dt: float = DT) -> np.ndarray:
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    text = "\n".join(f"{v:.17g}" for v in z) + "\n"
    out = subprocess.run([str(TOOL), "--omega", str(omega), "--zeta", str(zeta), "--q", str(q), "--r", str(r),
                          "--dt", str(dt)], input=text, capture_output=True, text=True, check=True)
    return np.loadtxt(out.stdout.splitlines(), delimiter=",")


def thesis_signal(seconds: float = 60.0, seed: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Thesis 5.2.3: d(t) = 10 sin t + sin 1.5t in white noise of variance 0.01, sampled at 100 Hz."""
    t = np.arange(0.0, seconds, DT)
    d = 10 * np.sin(t) + np.sin(1.5 * t)
    v = 10 * np.cos(t) + 1.5 * np.cos(1.5 * t)
    a = -10 * np.sin(t) - 2.25 * np.sin(1.5 * t)
    z = d + np.random.default_rng(seed).normal(0.0, 0.1, len(t))
    return z, d, v, a


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2)))


def test_c_filter_matches_numpy_reference() -> None:
    z, *_ = thesis_signal(20.0)
    c = c_filter(z, 1.0, 0.01, 0.05, 1e-5)
    ref = reference.run(z, 1.0, 0.01, 0.05, 1e-5, DT)[:, :3]
    scale = np.max(np.abs(ref), axis=0)
    assert np.max(np.abs(c - ref) / scale) < 1e-9


def test_thesis_differentiator_beats_finite_differencing() -> None:
    z, _d, v, a = thesis_signal()
    est = c_filter(z, 1.0, 0.01, 0.05, 1e-5)
    settle = 500  # 5 s: the filter starts from v = a = 0 (thesis Fig. 5.20 shows the same transient)
    # finite differencing as the thesis compares it: first and second central differences of z
    fd_v = np.zeros_like(z)
    fd_a = np.zeros_like(z)
    fd_v[1:-1] = (z[2:] - z[:-2]) / (2 * DT)
    fd_a[1:-1] = (z[2:] - 2 * z[1:-1] + z[:-2]) / DT**2
    kv, ka = rms(est[settle:, 1] - v[settle:]), rms(est[settle:, 2] - a[settle:])
    dv, da = rms(fd_v[settle:-1] - v[settle:-1]), rms(fd_a[settle:-1] - a[settle:-1])
    print(f"\nvelocity RMS: Kalman {kv:.4f}, finite difference {dv:.3f} (ratio {dv / kv:.1f})")
    print(f"acceleration RMS: Kalman {ka:.4f}, finite difference {da:.1f} (ratio {da / ka:.0f})")
    # Measured ratios are ~30 (velocity) and ~2600 (acceleration) over several seeds;
    # the bounds are a third of that, so a regression in the filter fails, noise does not.
    assert dv / kv > 10
    assert da / ka > 1000


def test_quantised_encoder_tracking_against_reference_truth() -> None:
    """A seat-like signal at 0.1 mm quantisation: the C filter's defaults give sub-mm, sub-cm/s errors."""
    t = np.arange(0.0, 20.0, DT)
    w = 2 * np.pi * 34 / 60
    d = 0.4 + 0.3 * np.sin(w * t) + 0.03 * np.sin(2 * w * t)
    v = 0.3 * w * np.cos(w * t) + 0.06 * w * np.cos(2 * w * t)
    z = np.floor(d / 1e-4) * 1e-4 + 0.5e-4  # mid-step of the count
    est = c_filter(z, 4.0, 1e-4, 5000.0, 1e-9)
    s = slice(200, None)
    assert rms(est[s, 0] - d[s]) < 1e-4
    assert rms(est[s, 1] - v[s]) < 0.01


def _c_filter_modes(z: np.ndarray, steady: int, lag: int, omega: float = 4.0, zeta: float = 1e-4, q: float = 1e6,
                    r: float = 1e-4**2 / 12) -> np.ndarray:
    text = "\n".join(f"{v:.17g}" for v in z) + "\n"
    out = subprocess.run([str(TOOL), "--omega", str(omega), "--zeta", str(zeta), "--q", str(q), "--r", str(r),
                          "--dt", str(DT), "--steady", str(steady), "--lag", str(lag)],
                         input=text, capture_output=True, text=True, check=True)
    return np.loadtxt(out.stdout.splitlines(), delimiter=",")


def _seat_positions(seconds: float = 20.0) -> np.ndarray:
    t = np.arange(0.0, seconds, DT)
    return (np.floor((0.5 + 0.3 * np.sin(3.56 * t) + 0.05 * np.sin(7.12 * t)) / 1e-4) + 0.5) * 1e-4


def test_c_lag1_smoother_matches_numpy_reference() -> None:
    """The node's inverse-free lag-1 step equals the RTS step with an explicit inverse."""
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    z = _seat_positions()
    c = _c_filter_modes(z, steady=0, lag=1)[:, 3:]
    ref = reference.run_lagged(z, 4.0, 1e-4, 1e6, 1e-4**2 / 12, DT)[:, :3]
    scale = np.max(np.abs(ref), axis=0)
    # 1e-6 relative: the reference inverts P(k|k-1) (condition number ~1e10 with R = 8e-10 m^2),
    # losing ~10 of double's 16 digits; the node's form needs no inverse
    assert np.max(np.abs(c - ref) / scale) < 1e-6


def test_c_steady_state_mode_converges_to_the_full_filter() -> None:
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    z = _seat_positions()
    full = _c_filter_modes(z, steady=0, lag=1)
    steady = _c_filter_modes(z, steady=1, lag=1)
    late = slice(1000, None)  # after 10 s the full filter's gain has reached its fixed point
    # float arithmetic: ~1e-5 m/s and ~1e-3 m/s^2 (see nodes/tests/test_kalman_differentiator.c)
    assert np.max(np.abs(full[late, 1] - steady[late, 1])) < 1e-4
    assert np.max(np.abs(full[late, 5] - steady[late, 5])) < 1e-2


# -- the SYNC latch: samples taken behind a frame, moved back to the grid (DESIGN section 3) -----------------

def _jittered_seat(seconds: float = 20.0, seed: int = 3, ppm: float = 40.0) -> tuple[np.ndarray, ...]:
    """A seat-like signal sampled late by a SYNC's wait behind a frame (uniform 0-135 us), at 0.1 mm/count,
    and the node's latched microsecond counter (its crystal ``ppm`` fast, from an arbitrary start, mod 2^31)."""
    rng = np.random.default_rng(seed)
    n = round(seconds / DT)
    delay = rng.uniform(0.0, 135e-6, n)
    t = np.arange(n) * DT

    def pos(tt: np.ndarray) -> np.ndarray:
        out: np.ndarray = 0.5 + 0.3 * np.sin(3.56 * tt) + 0.05 * np.sin(7.12 * tt)
        return out

    acc = -0.3 * 3.56**2 * np.sin(3.56 * t) - 0.05 * 7.12**2 * np.sin(7.12 * t)
    z = (np.floor(pos(t + delay) / 1e-4) + 0.5) * 1e-4
    latch = np.round(2**31 - 5e6 + (t + delay) * (1 + ppm * 1e-6) * 1e6).astype(np.int64) % 2**31  # wraps
    return z, latch, acc, delay


def test_latch_offsets_recover_the_sync_delay() -> None:
    """numpy reference against simulated truth: the offsets are the delays less their mean (the grid's constant
    delay), through the counter's wrap and a 40 ppm crystal. Measured 3.8 us RMS (39 us of jitter), mean -0.15 us;
    after a lost SYNC 3.3 us: bounds ~1.5-2.5x (deterministic: seeded)."""
    _z, latch, _acc, delay = _jittered_seat()
    off = reference.latch_offsets(latch, DT)
    settled = slice(300, None)  # the tracker's gain 0.01: ~1 s to find the grid's level and slope
    err = off[settled] - (delay[settled] - delay[settled].mean())
    assert rms(err) < 6e-6
    assert abs(err.mean()) < 0.4e-6
    # a lost SYNC (an interval of 2T) restarts the tracker: offset 0 there, recovered again after ~1 s
    gap = np.delete(latch, 1000)
    off_gap = reference.latch_offsets(gap, DT)
    assert off_gap[1000] == 0.0 and off_gap[1001] == 0.0
    after = slice(1400, None)
    assert rms(off_gap[after] - (np.delete(delay, 1000)[after] - np.delete(delay, 1000)[after].mean())) < 5e-6


def test_c_latched_filter_matches_numpy_and_halves_the_acceleration_error() -> None:
    if not TOOL.exists():
        pytest.fail(f"{TOOL} is not built: run `make build`")
    z, latch, acc, _delay = _jittered_seat()
    r = 1e-4**2 / 12
    text = "\n".join(f"{v:.17g},{int(lt)}" for v, lt in zip(z, latch, strict=True)) + "\n"
    out = subprocess.run([str(TOOL), "--omega", "4", "--zeta", "1e-4", "--q", "1e6", "--r", str(r), "--dt", str(DT),
                          "--lag", "1", "--latch", "1"], input=text, capture_output=True, text=True, check=True)
    c = np.loadtxt(out.stdout.splitlines(), delimiter=",")[:, 3:]
    ref = reference.run_lagged(z, 4.0, 1e-4, 1e6, r, DT, reference.latch_offsets(latch, DT))[:, :3]
    scale = np.max(np.abs(ref), axis=0)
    assert np.max(np.abs(c - ref) / scale) < 1e-6  # as the lag-1 comparison above (the reference's inverse)
    nominal = reference.run_lagged(z, 4.0, 1e-4, 1e6, r, DT)[:, :3]
    t = np.arange(len(z)) * DT
    z0 = (np.floor((0.5 + 0.3 * np.sin(3.56 * t) + 0.05 * np.sin(7.12 * t)) / 1e-4) + 0.5) * 1e-4
    unjittered = reference.run_lagged(z0, 4.0, 1e-4, 1e6, r, DT)[:, :3]
    s = slice(301, None)  # row k is sample k-1
    with_latch, without = rms(c[s, 2] - acc[300:-1]), rms(nominal[s, 2] - acc[300:-1])
    floor = rms(unjittered[s, 2] - acc[300:-1])
    print(f"\nacceleration RMS error against truth: {with_latch:.3f} m/s^2 with the latch, {without:.3f} without, "
          f"{floor:.3f} sampled on the grid")
    # measured 0.377 with the latch, 0.554 without, 0.374 without jitter (quantisation at 0.1 mm/count): the
    # latch removes the jitter's share; bounds at 2x the measured remainder (0.6 %) and half the jitter's share
    assert with_latch < 1.012 * floor
    assert without > floor + 0.5 * (without - floor) > with_latch
