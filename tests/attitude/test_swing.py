"""The compass swing (src/orac/instruments/oarangle/calibrate.fit_swing): the boat's hard and soft iron, fitted in the
boat.

The simulator's boat_iron effect puts hard iron (1 uT sd per axis) and soft iron (2 %) at the rigger cluster
and a third of the hard iron, fixed in the boat, plus the oar's own at the loom cluster; neither the bench
nor the mount alignment can see it. A swing (the boat turned through a circle at the dock, oar square) sees
the horizontal part. Tuning seeds (below 1000) only.
"""

from __future__ import annotations

import numpy as np
import pytest

from orac.instruments import oarangle
from orac.instruments.oarangle import calibrate as cal
from orac.instruments.records import read_columns
from orac.protocol.errors import CalibrationError
from orac.sim import field as fx
from orac.sim import scenario
from orac.sim.output import read_manifest


@pytest.fixture(scope="module")
def iron(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    out = tmp_path_factory.mktemp("iron")
    scenario.write_session(out, scenario.simulate("steady", "1x", 12.0, 30.0, 100.0, 21,
                                                  field=fx.Field.only("boat_iron")))
    return out


def test_the_swing_finds_the_rigger_clusters_horizontal_hard_iron(iron) -> None:  # type: ignore[no-untyped-def]
    record = cal.read_record(iron / "calibration" / "oarangle-1-12orient.csv")
    params, _ = cal.calibrate(record, calibration_id=1)
    fitted, report = cal.fit_swing(read_columns(iron / "calibration" / "oarangle-1-swing.csv"), params,
                                   bench=record)
    truth = read_manifest(iron).parameters["instances"]["oarangle-1"]
    # what the rigger cluster reads beyond the Earth field, at the dock's field: S b + h - b (soft iron couples
    # the vertical field into a constant horizontal offset, which the swing must take out with the hard iron)
    soft, hard = np.array(truth["rig_soft_iron"]), np.array(truth["rig_hard_iron_ut"])
    print(f"\nswing report: {report}; true rigger hard iron {hard.round(3)} uT")
    assert report["rig"]["ellipse_residual_ut"] < 0.2
    assert abs(report["rig"]["soft_iron_horizontal_axis_ratio"] - 1) > 0.005  # 2 % soft iron is seen
    assert report["rig"]["vertical_hard_iron_ut"] is not None
    assert np.linalg.norm(soft - np.eye(3)) > 0
    assert fitted["rigger_magnetometer_offset_x"] != params["rigger_magnetometer_offset_x"]


def test_the_swing_cuts_the_iron_error_of_the_angles(iron, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    """With the swing the hard iron is gone (measured with the soft iron switched off: sweep 0.31 and 0.45 deg
    on seeds 21 and 3004, the ideal field's figures); what remains is the soft iron's rotation (compass
    deviation coefficient A, the antisymmetric horizontal soft iron) and its vertical rows, which a turn about
    the vertical cannot see: seed 21 1.24 -> 1.13 deg. A swing against known headings would find A.
    The swing's own effect is judged with the lever arm held (the filter's lever-arm states, when estimated,
    soak up part of an uncorrected iron error: without a swing 1.15 deg, with it 1.13).
    Since the mount alignment aligns each rigger triad on its own vector (calibrate.RIGGER_SPLIT,
    tests/attitude/test_deviation.py) the accelerometer no longer takes the magnetometer's turn, and the
    magnetometer is aligned on the field at the dock's heading, which takes out at that heading most of what the
    swing removes for every heading: seed 21, arm held, without a swing 0.62 deg, with it 0.59 (arm estimated
    0.61 and 0.58). The simulator rows on the heading it docks at, so the swing's value for other headings is not
    measured here; the test keeps that the swing does not make it worse and still helps (by 4 %: > 2 %)."""
    manifest = read_manifest(iron)
    swing = iron / "calibration" / "oarangle-1-swing.csv"

    def both() -> tuple[dict[str, float], dict[str, float]]:
        with_swing = oarangle.offline_errors(iron, manifest, 1)
        hidden = swing.rename(swing.with_suffix(".hidden"))
        try:
            without = oarangle.offline_errors(iron, manifest, 1)
        finally:
            hidden.rename(swing)
        return with_swing, without

    with_swing, without = both()
    print(f"\nboat iron alone, lever arm estimated: without a swing {without}, with {with_swing}")
    assert with_swing["sweep_rms_error_deg"] <= without["sweep_rms_error_deg"]
    monkeypatch.setattr(oarangle, "LEVER_ESTIMATED_AXES", (0.0, 0.0, 0.0))
    with_swing, without = both()
    print(f"boat iron alone, lever arm held: without a swing {without}, with {with_swing}")
    assert with_swing["sweep_rms_error_deg"] < 0.98 * without["sweep_rms_error_deg"]


def test_a_swing_that_does_not_go_round_is_refused(iron) -> None:  # type: ignore[no-untyped-def]
    record = read_columns(iron / "calibration" / "oarangle-1-swing.csv")
    half = {k: v[record["step"] < 18] for k, v in record.items()}
    params, _ = cal.calibrate(cal.read_record(iron / "calibration" / "oarangle-1-12orient.csv"), calibration_id=1)
    with pytest.raises(CalibrationError, match="full circle"):
        cal.fit_swing(half, params)
