"""Shared fixtures of the force-node tests: one simulated session (with calibration rigs) per test run."""

from __future__ import annotations

from pathlib import Path

import pytest

from orac.sim import scenario
from orac.sim.output import Manifest, read_manifest


@pytest.fixture(scope="session")
def session_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("forces-sim")
    scenario.generate(out, seconds=30.0, rate_spm=30.0, seed=3)
    return out


@pytest.fixture(scope="session")
def manifest(session_dir: Path) -> Manifest:
    return read_manifest(session_dir)
