"""The held-out evaluation and the uncertainty budget: figures named as the demo's, mean and worst per key."""

from __future__ import annotations

import numpy as np

from orac import bench_budget, evaluate
from sim import field as fx


def test_summary_keeps_the_worst_magnitude_and_its_sign() -> None:
    runs = [{"boat_distance_error_pct": 0.2}, {"boat_distance_error_pct": -0.4}, {"boat_distance_error_pct": 0.1}]
    s = evaluate.summarise(runs, ("boat_distance_error_pct",))
    assert s["boat_distance_error_pct_worst"] == -0.4
    assert np.isclose(s["boat_distance_error_pct_mean"], -0.1 / 3, atol=1e-5)


def test_a_short_held_out_run_reports_every_headline_figure() -> None:
    result = evaluate.run([3002], [26.0], fx.Field.build("typical"), seconds=10.0)
    for key in evaluate.HEADLINE:
        assert f"{key}_mean" in result and f"{key}_worst" in result, key
    assert result["field"]["preset"] == "typical" and result["tuning_seeds"] == "1-999"
    # sanity, not bounds (those are the evaluation's output): every figure is finite and physical
    assert 0 < result["pin_force_rms_error_pct_fs_worst"] < 10
    assert 0 < result["seat_velocity_rms_error_m_s_worst"] < 0.1


def test_the_budget_names_the_effect_that_matters() -> None:
    """The boat's iron (what the compass swing cannot see of it: the soft iron's rotation) must dominate the
    sweep budget over the stretcher's drift, which cannot touch the oar's angle; and the stretcher's drift
    must show in the stretcher's force, not the oar's."""
    b = bench_budget.budget(["boat_iron", "stretcher_drift"], [3002], [26.0], 10.0)
    sweep = b["figures"]["sweep_rms_error_deg"]
    assert sweep["largest"] == "boat_iron"
    assert sweep["contributions"]["boat_iron"] > 0.3 > sweep["contributions"].get("stretcher_drift", 0.0)
    force = b["figures"]["stretcher_force_rms_error_pct_fs"]["contributions"]
    assert force.get("stretcher_drift", 0.0) >= force.get("boat_iron", 0.0)
