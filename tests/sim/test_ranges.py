"""Default scenarios land in published ranges for their boat type."""

from __future__ import annotations

import pytest

from orac.sim.scenario import Session, simulate


def test_elite_single_at_race_pace(single_minute: Session) -> None:
    s = single_minute.summary
    assert s["boat_type"] == "1x"
    assert 33.5 <= s["stroke_rate_spm"] <= 34.5
    # Elite men's single, 32-36 spm: about 4.8-5.1 m/s (world best 6:30.7 for 2000 m = 5.12 m/s
    # average including the start; race pace 6:35-6:50 = 4.9-5.1 m/s; Kleshnev, "Biomechanics of
    # Rowing", 2016, ch. 2, and World Rowing results).
    assert 4.8 <= s["mean_boat_speed_m_s"] <= 5.1
    # Speed varies by roughly +-10-20 % through the stroke (peak to peak 20-40 % of the mean):
    # Kleshnev 2016 (boat speed variation in M1x); Hill & Fahrig, Scand J Med Sci Sports 2009.
    assert 20.0 <= s["boat_speed_variation_pct"] <= 40.0
    # Sculling catch near -60 deg, finish near +40 deg (Kleshnev 2016, table of oar angles for
    # elite scullers: catch -58 to -65, finish +38 to +45).
    assert -66.0 <= s["catch_angle_deg"] <= -56.0
    assert 36.0 <= s["finish_angle_deg"] <= 46.0
    # Drive about 0.6-0.75 s at 32-36 spm (rhythm 35-45 %), Kleshnev 2016.
    assert 0.55 <= s["drive_time_s"] <= 0.8
    # Elite heavyweight men sustain about 450-550 W at race pace (Kleshnev 2016; Hagerman 1984).
    assert 420 <= s["mean_power_per_rower_w"] <= 580
    # Blade propulsive efficiency 70-85 % (Affeld et al. 1993; Kleshnev 1999).
    assert 70 <= s["blade_efficiency_pct"] <= 85


@pytest.mark.parametrize(
    ("boat", "lo", "hi"),
    [
        # Race-pace averages from world best times for 2000 m (World Rowing, men): 2x 5:59.7
        # (5.56 m/s), 4x 5:32.3 (6.02), 8+ 5:18.7 (6.27); pace at steady 36 spm a little below.
        ("2x", 5.2, 5.7),
        ("8+", 5.7, 6.4),
    ],
)
def test_crew_boats_at_race_pace(boat: str, lo: float, hi: float) -> None:
    s = simulate("steady", boat, seconds=8.0, rate_spm=36.0, seed=2, calibration=False).summary
    assert lo <= s["mean_boat_speed_m_s"] <= hi
    if boat == "8+":
        # Sweep: catch about -50 to -58 deg, finish about +30 to +38 deg (Kleshnev 2016).
        assert -60.0 <= s["catch_angle_deg"] <= -50.0
        assert 30.0 <= s["finish_angle_deg"] <= 38.0
        assert 15.0 <= s["boat_speed_variation_pct"] <= 35.0  # eights vary less than singles


def test_light_paddling_and_race_start() -> None:
    light = simulate("light-paddling", "1x", seconds=12.0, seed=2, calibration=False).summary
    # Light paddling at 20 spm: 3-4 m/s, a 2:05-2:45 split (coaching practice).
    assert 3.0 <= light["mean_boat_speed_m_s"] <= 4.2
    assert 19.0 <= light["stroke_rate_spm"] <= 21.0


def test_race_start_accelerates_from_rest(race_start: Session) -> None:
    v = race_start.truth["boat_velocity_m_s"].values
    assert v[0] == 0.0
    assert v[-300:].mean() > 4.5  # at race pace within about 15 s
    assert race_start.summary["stroke_rate_spm"] > 38.0  # start rates are high
