"""What a user knows, apart from truth: the whole session's configuration builds with the truth absent.

The simulator writes ``setup.json`` (the rig as measured, data-sheet values, the nodes), ``stimulus/`` and
``calibration/`` (bench rigs, in-boat poses, tare windows, the rest recording, a surveyed course) beside the
truth (``scenario.json``, ``truth.parquet``). Configuration must come from the first group only.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from orac.gateway.config import parse
from orac.instruments import node_configs
from orac.sim import field as fx
from orac.sim import scenario
from orac.sim.output import read_manifest, read_setup


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("field-session")
    scenario.write_session(out, scenario.simulate("steady", "1x", 6.0, 30.0, 100.0, 3005, field=fx.Field.build()))
    return out


def test_the_configuration_builds_with_the_truth_absent(session: Path, tmp_path: Path) -> None:
    user = tmp_path / "user"
    user.mkdir()
    shutil.copy(session / "setup.json", user / "setup.json")
    shutil.copytree(session / "stimulus", user / "stimulus")
    shutil.copytree(session / "calibration", user / "calibration")
    assert not (user / "scenario.json").exists() and not (user / "truth.parquet").exists()
    nodes = node_configs(user)
    assert {n["kind"] for n in nodes} == {"seat", "oarlock", "stretcher", "oarangle", "boat", "hr"}
    config = parse({"boat": "test", "sample_rate_hz": 100.0, "recording_dir": str(tmp_path / "rec"),
                    "nodes": nodes})
    assert len(config.nodes) == len(nodes)
    assert node_configs(user) == node_configs(session)  # the truth beside it changes nothing


def test_what_the_user_knows_is_not_the_truth(session: Path) -> None:
    """In the typical field the rig as measured, the lever arm and the tare differ from the simulator's own."""
    setup, manifest = read_setup(session), read_manifest(session)
    true_rig = manifest.parameters["rigging"]
    assert any(setup["rig"][k] != true_rig[k] for k in scenario.RIG_TOLERANCE_M)
    for k, tol in scenario.RIG_TOLERANCE_M.items():
        assert abs(setup["rig"][k] - true_rig[k]) < 5 * tol
    true_lever = np.array(manifest.parameters["instances"]["oarangle-1"]["loom_cluster_m"])
    assert not np.allclose(setup["loom_cluster_m"], true_lever)
    assert "instances" not in setup and "rigging" not in setup and "field" not in setup
    oarlock = next(n for n in node_configs(session) if n["kind"] == "oarlock")["parameters"]
    true_c0 = manifest.parameters["instances"]["oarlock-1"]["c0_v"]
    assert oarlock["c0"] != true_c0  # the tare found the installation offset, which the bench did not know
