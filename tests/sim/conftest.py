"""Shared simulated sessions (generated once per test run: the model is the slow part)."""

from __future__ import annotations

from pathlib import Path

import pytest

from orac.sim.scenario import Session, simulate


@pytest.fixture(scope="session")
def single_minute() -> Session:
    """An elite men's single at 34 spm for a steady minute."""
    return simulate("single-steady", "1x", seconds=60.0, rate_spm=34.0, seed=3)


@pytest.fixture(scope="session")
def race_start() -> Session:
    return simulate("race-start", "1x", seconds=20.0, seed=4, calibration=False)


@pytest.fixture(scope="session")
def eight() -> Session:
    return simulate("steady", "8+", seconds=12.0, rate_spm=36.0, seed=5, calibration=False)


@pytest.fixture(scope="session")
def default_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from orac.sim.scenario import generate

    out = tmp_path_factory.mktemp("default")
    generate(out)
    return out
