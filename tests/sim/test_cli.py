"""`orac sim` command line, the output files and the default scenario's contract."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from orac.sim.cli import main
from orac.sim.output import read_manifest, read_stimulus, read_truth


def test_default_scenario_contract(default_dir: Path) -> None:
    manifest = read_manifest(default_dir)
    assert manifest.n_samples == 3000 and manifest.sample_rate_hz == 100.0
    seat = [n for n in manifest.nodes if n.kind == "seat"]
    assert seat[0].node_id == 0x20 and seat[0].stimulus == "stimulus/seat-1.csv"
    cols, units, m2 = read_truth(default_dir / "truth.parquet")
    for name in ("t_s", "seat1_position_m", "seat1_velocity_m_s", "seat1_accel_m_s2", "seat1_encoder_counts"):
        assert name in cols and units[name]
    counts = read_stimulus(default_dir / "stimulus" / "seat-1.csv")["encoder_counts"]
    np.testing.assert_array_equal(counts, np.floor(cols["seat1_position_m"] / 5e-5).astype(np.int64))
    np.testing.assert_array_equal(counts, cols["seat1_encoder_counts"])
    assert m2.n_samples == manifest.n_samples


def test_every_node_has_a_stimulus_file_with_documented_columns(default_dir: Path) -> None:
    manifest = read_manifest(default_dir)
    kinds = sorted({n.kind for n in manifest.nodes})
    assert kinds == ["boat", "hr", "oarangle", "oarlock", "seat", "stretcher"]
    ids = [n.node_id for n in manifest.nodes]
    assert len(ids) == len(set(ids))
    for node in manifest.nodes:
        path = default_dir / node.stimulus
        header = [ln for ln in path.read_text().splitlines()[:20] if ln.startswith("#")]
        data = read_stimulus(path)
        assert all(v.size == manifest.n_samples for v in data.values())
        for name in data:
            assert any(f"column {name} unit=" in ln for ln in header)
    assert set(manifest.parameters["scalings"]) == set(kinds)


def test_json_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["--scenario", "steady", "--boat", "2x", "--rate", "30", "--seconds", "6", "--out", str(tmp_path),
               "--json", "--quiet", "--no-calibration"])  # fmt: skip
    assert rc == 0
    out = capsys.readouterr().out.strip().splitlines()
    summary = json.loads(out[-1])
    for key in ("boat_type", "stroke_rate_spm", "mean_boat_speed_m_s", "boat_speed_variation_pct", "catch_angle_deg",
                "finish_angle_deg", "momentum_balance_error_pct", "power_balance_error_pct"):  # fmt: skip
        assert key in summary
    assert summary["boat_type"] == "2x"
    assert (tmp_path / "stimulus" / "oarlock-4.csv").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--rate", "50"], "outside 18-40"),
        (["--scenario", "nope"], "unknown scenario"),
        (["--seconds", "-1"], "seconds must be positive"),
        (["--pressure", "3"], "pressure"),
    ],
)
def test_bad_parameters_give_clear_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err


def test_bad_boat_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--boat", "3x"])
    assert "invalid choice" in capsys.readouterr().err


def test_list(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--list"]) == 0
    out = capsys.readouterr().out
    for name in ("steady", "race-start", "light-paddling", "rate-ladder", "single-steady"):
        assert name in out
