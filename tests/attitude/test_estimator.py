"""The C attitude estimator against its numpy reference, the Wahba optimum and the Cramer-Rao bound."""

from __future__ import annotations

import numpy as np
import pytest

from orac.bench import attitude as bench
from orac.instruments.oarangle import reference as ref

pytestmark = pytest.mark.skipif(not bench.TOOL.exists(), reason="build/host not built (cmake --build build/host)")

SIG = np.array([bench.MAG_NOISE / bench.FIELD_UT, bench.ACC_NOISE / bench.G])
WEIGHT = float((SIG[0] / SIG[1]) ** 2)


def _unit(obs: np.ndarray) -> np.ndarray:
    u = obs.reshape(-1, 4, 3)
    out: np.ndarray = u / np.linalg.norm(u, axis=2, keepdims=True)
    return out


def test_c_matches_numpy_reference_on_shared_vectors() -> None:
    rng = np.random.default_rng(11)
    a = bench._rotations(rng, 0, 180, 400)
    obs = bench.observations(rng, a)
    c = bench._run_tool(obs, WEIGHT, [])
    r = np.array([ref.estimate(o, None, WEIGHT)[0] for o in obs])
    # float (the node's precision) against float64: inputs are rounded to 24 bits (6e-8) and the weak
    # axis amplifies by ~1/sin(21.5 deg); 2e-5 rad is 50x under the noise-driven error (~9e-3 rad).
    assert float(np.max(bench._angle_error(c, r))) < 2e-5


def test_c_sequence_matches_reference_sequence() -> None:
    """Tracking mode (the previous estimate as reference) on a smooth rotation sequence."""
    rng = np.random.default_rng(5)
    t = np.arange(300) / 100.0
    angle = 3.0 * np.sin(2 * np.pi * 0.5 * t)  # sweeps through +-172 deg: the Gibbs vector's singularity
    axis = np.array([0.2, 0.3, 0.93]) / np.linalg.norm([0.2, 0.3, 0.93])
    a = np.array([ref.cayley(axis * np.tan(x / 2)) if abs(np.cos(x / 2)) > 1e-9 else -np.eye(3) for x in angle])
    obs = bench.observations(rng, a)
    c = _sequence(obs)
    prev = None
    r = []
    for o in obs:
        prev, _w, _reset = ref.estimate(o, prev, WEIGHT)
        r.append(prev)
    assert float(np.max(bench._angle_error(c, np.array(r)))) < 2e-5  # as above
    # and it tracks truth at the noise level through 180 deg
    assert bench._rms_deg(bench._angle_error(c, a)) < 1.2 * np.degrees(ref.crb_rms(_nominal(), SIG))


def _sequence(obs: np.ndarray) -> np.ndarray:
    import subprocess

    text = "\n".join(" ".join(f"{v:.9g}" for v in row) for row in obs) + "\n"
    out = subprocess.run(
        [str(bench.TOOL), "--base-weight", f"{WEIGHT:.9g}"], input=text, capture_output=True, text=True, check=True
    ).stdout
    res: np.ndarray = np.array([[float(x) for x in ln.split()] for ln in out.splitlines()])[:, :9].reshape(-1, 3, 3)
    return res


@pytest.mark.parametrize(("lo", "hi"), [(0, 60), (120, 170), (170, 180)])
def test_within_five_percent_of_the_cramer_rao_bound(lo: float, hi: float) -> None:
    rng = np.random.default_rng(int(lo) + 1)
    a = bench._rotations(rng, lo, hi, 4000)
    obs = bench.observations(rng, a)
    orac = bench._rms_deg(bench._angle_error(bench._run_tool(obs, WEIGHT, []), a))
    unit = _unit(obs)
    wahba = bench._rms_deg(
        bench._angle_error(np.array([ref.davenport(u[[2, 3]], u[[0, 1]], np.array([1, WEIGHT])) for u in unit]), a)
    )
    crb = float(np.degrees(ref.crb_rms(_nominal(), SIG)))
    # 4000 rotations: the RMS of a chi-square-like error has a relative standard error ~1/sqrt(2 n) = 1.1 %,
    # so 5 % is the bound with margin for 3-sigma sampling noise (3.4 %) only if the bias is < 1.6 %;
    # the paired comparison with the Wahba optimum on the same draws is the sharp check (0.5 %).
    assert orac < 1.05 * crb
    assert abs(orac / wahba - 1) < 0.005


def _nominal() -> np.ndarray:
    dip = np.radians(bench.DIP_DEG)
    return np.array([[np.cos(dip), 0.0, -np.sin(dip)], [0.0, 0.0, 1.0]])


def test_plain_rodrigues_degrades_near_180_deg() -> None:
    """Why the reference matters: eq. 4.50 without it is far from the bound near 180 deg."""
    rng = np.random.default_rng(3)
    a = bench._rotations(rng, 175, 180, 1000)
    unit = _unit(bench.observations(rng, a))
    plain = np.array([ref.cayley(ref.olae(u[[2, 3]], u[[0, 1]], np.array([1, WEIGHT]))) for u in unit])
    crb = float(np.degrees(ref.crb_rms(_nominal(), SIG)))
    assert bench._rms_deg(bench._angle_error(plain, a)) > 1.3 * crb


def test_cayley_is_not_the_misprinted_4_51() -> None:
    b = np.array([0.3, -0.2, 0.5])
    a = ref.cayley(b)
    assert np.allclose(a @ a.T, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(a), 1.0)
    d = float(np.linalg.norm(b))  # eq. 4.51 as printed divides by ||b||, not 1 + b'b
    printed = 2 / d * (np.outer(b, b) + np.eye(3) + ref.skew(b)) - np.eye(3)
    assert not np.allclose(printed @ printed.T, np.eye(3), atol=1e-3)


def test_angles_round_trip_both_sides() -> None:
    from orac.sim.scenario import oar_rotation

    rng = np.random.default_rng(2)
    sweep, tilt, feather = rng.uniform(-1.2, 0.8, 50), rng.uniform(-0.1, 0.1, 50), rng.uniform(0, 1.57, 50)
    for side in (1, -1):
        rot = oar_rotation(side, sweep, tilt, feather)
        got = np.array([ref.angles(r, starboard=side < 0) for r in rot])
        assert np.allclose(got, np.column_stack([sweep, tilt, feather]), atol=1e-9)
