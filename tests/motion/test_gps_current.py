"""GPS on the gateway (beyond the thesis): speed over ground and the water current.

A 0.3 m/s current along the course: the impeller reads the water, so alone it
is off by the current; with the NMEA receiver the fusion estimates both the
speed over ground and the current. Without GPS the stream says it cannot see
a current. Bad sentences and lost fixes are flagged, never used.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from orac.gateway import fusion, gps
from orac.sim import gps as simgps
from tests.motion import harness as h

CURRENT = 0.3
SETTLE = 200


@pytest.fixture(scope="module")
def current_session() -> h.Prepared:
    return h.prepare(seconds=60.0, seed=5, current_m_s=CURRENT)


def _fixes(p: h.Prepared, config: simgps.GpsConfig | None = None) -> tuple[list[gps.Fix], gps.NmeaParser]:
    config = config or simgps.GpsConfig()
    epochs = simgps.sentences(p.truth["t_s"], p.truth["boat_distance_m"], p.truth["boat_velocity_m_s"],
                              h.EPOCH_S, config, seed=7)
    return gps.parse_lines(line for _, s in epochs for line in s.splitlines())


Outputs = list[dict[str, float] | None]


def _run(p: h.Prepared, source: fusion.GpsSource | None) -> tuple[fusion.MotionProcessor, Outputs]:
    proc = fusion.processor_for(h.config(), gps=source)
    assert proc is not None
    return proc, fusion.replay(p.records, proc)


def test_speed_over_ground_and_current_with_gps(current_session: h.Prepared) -> None:
    p = current_session
    fixes, parser = _fixes(p)
    assert parser.bad_checksum == 0 and len(fixes) == 300
    proc, out = _run(p, gps.ListSource(fixes))
    idx, v = h.stream(out, "velocity", proc.lag_samples)
    ok = idx >= SETTLE
    sog = h.rms(v[ok] - p.truth["boat_velocity_m_s"][idx[ok]])
    idx_u, u = h.stream(out, "current", proc.lag_samples)
    current_err = h.rms(u[idx_u >= 1000] - CURRENT)  # after 10 s: the current is a slow state
    # without GPS the best estimate of the speed is the speed through the water: off by the current
    proc0, out0 = _run(p, None)
    idx0, v0 = h.stream(out0, "velocity", proc0.lag_samples)
    ok0 = idx0 >= SETTLE
    impeller_only = h.rms(v0[ok0] - p.truth["boat_velocity_m_s"][idx0[ok0]])
    print(f"\nwith GPS: speed over ground RMS error {sog:.4f} m/s, current {np.mean(u[idx_u >= 1000]):.3f} m/s "
          f"(truth {CURRENT}, RMS error {current_err:.4f}); without GPS: {impeller_only:.3f} m/s off")
    # bounds of the issue; measured ~0.01 and ~0.01 (GPS Doppler noise 0.05 m/s at 5 Hz, fused
    # with the accelerometer, averages down by ~sqrt(5 x 10))
    assert sog <= 0.05
    assert current_err <= 0.05
    assert abs(impeller_only - CURRENT) < 0.05  # the impeller-only estimate is off by the current
    assert all(o is not None and o["current_observable"] == 1.0 for o in out[-100:])


def test_without_gps_the_current_is_unobservable(current_session: h.Prepared) -> None:
    _, out = _run(current_session, None)
    last = out[-1]
    assert last is not None
    assert last["current_observable"] == 0.0 and "current" not in last
    assert "current_unobservable" in fusion.flag_names(last["status"])


def test_bad_checksums_and_lost_fix_are_flagged(current_session: h.Prepared) -> None:
    p = current_session
    config = simgps.GpsConfig(bad_checksum_fraction=0.2, no_fix=((20.0, 30.0),))
    fixes, parser = _fixes(p, config)
    assert parser.bad_checksum > 50  # ~20 % of 600 sentences, counted and dropped
    assert parser.no_fix > 30  # 10 s at 5 Hz without fix (less those whose RMC was corrupted)
    assert all(not f.valid for f in fixes if 20.0 <= f.time_s - h.EPOCH_S < 30.0)
    proc, out = _run(p, gps.ListSource(fixes))
    lost = [k for k, o in enumerate(out) if o is not None and "gps_lost" in fusion.flag_names(o["status"])]
    assert lost, "a GPS outage must be flagged"
    later = [k for k in lost if k >= 300]  # before the first good fix the GPS is (rightly) lost too
    # flagged ~2 s (GPS_TIMEOUT_S after the last good fix, which a corrupted sentence may make
    # earlier) into the 10 s outage, until the first fix after it
    assert later and 2000 <= min(later) <= 2000 + 250 and max(later) <= 3000 + 10
    idx, v = h.stream(out, "velocity", proc.lag_samples)
    ok = idx >= SETTLE
    assert h.rms(v[ok] - p.truth["boat_velocity_m_s"][idx[ok]]) <= 0.05  # the outage costs little


def test_receiver_reads_a_pseudo_terminal(current_session: h.Prepared) -> None:
    """The simulator writes NMEA to a pty; the gateway's pyserial reader parses it."""
    p = current_session
    epochs = simgps.sentences(p.truth["t_s"][:1000], p.truth["boat_distance_m"][:1000],
                              p.truth["boat_velocity_m_s"][:1000], h.EPOCH_S, seed=3)
    path, thread = simgps.serve_pty(epochs)
    receiver = gps.SerialReceiver(path)
    fixes: list[gps.Fix] = []
    deadline = time.monotonic() + 10.0
    while len(fixes) < len(epochs) and time.monotonic() < deadline:
        fixes.extend(receiver.poll())
        time.sleep(0.05)
    receiver.close()
    thread.join(timeout=5)
    assert len(fixes) == len(epochs) == 50
    assert all(f.valid for f in fixes)
    true_v = np.interp([f.time_s - h.EPOCH_S for f in fixes], p.truth["t_s"], p.truth["boat_velocity_m_s"])
    assert h.rms(np.array([f.speed_m_s for f in fixes]) - true_v) < 0.1  # 0.05 m/s Doppler noise
