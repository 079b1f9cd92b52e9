"""The boat computer's install: ``pip install 'orac[gateway]'`` into a fresh venv (non-editable, pinned by
constraints.txt) runs ``orac gateway --check`` on the example boat file without the shore's and the simulator's
packages. ``make test-install`` runs it alone (``make test`` through ``-m integration``); it needs a package index
or a wheel cache (``PIP_FIND_LINKS``) that holds the gateway's packages, and is skipped where neither answers.
Measured here (make test-install): 22 s with the packages at hand, 3 min 5 s the first time, nearly all of it pip
fetching numpy, scipy and pyarrow. The venv and its build directory are removed afterwards."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
BOAT_FILE = ROOT / "docs" / "boat.example.toml"
NOT_ON_THE_BOAT = ("duckdb", "psycopg", "psycopg-binary", "garmin-fit-sdk", "fitparse", "playwright", "pytest")
# filterpy (the gateway's Kalman filter) declares matplotlib for its plotting helpers; the gateway never imports it
MATPLOTLIB_ONLY_FOR = "filterpy"
OFFLINE = ("Could not find a version", "No matching distribution", "NewConnectionError", "Temporary failure in name",
           "Network is unreachable", "ConnectTimeoutError", "ReadTimeoutError", "Failed to establish a new connection",
           "ProxyError", "Could not fetch URL")


@pytest.fixture(scope="module")
def venv() -> Iterator[Path]:
    work = Path(tempfile.mkdtemp(prefix="orac-gateway-install-"))
    try:
        env = work / "gw"
        subprocess.run([sys.executable, "-m", "venv", str(env)], check=True, capture_output=True, timeout=120)
        r = subprocess.run([str(env / "bin" / "pip"), "install", "-q", "--disable-pip-version-check",
                            "-c", str(ROOT / "constraints.txt"), f"{ROOT}[gateway]"],
                           capture_output=True, text=True, timeout=1500, cwd=work)  # fmt: skip
        if r.returncode != 0 and any(mark in r.stderr for mark in OFFLINE):
            pytest.skip(f"no package index or wheel cache holds the gateway's packages: {r.stderr[-500:]}")
        assert r.returncode == 0, r.stderr[-3000:]
        yield env
    finally:
        shutil.rmtree(work, ignore_errors=True)


def test_the_gateway_install_has_no_shore_or_simulator_packages(venv: Path) -> None:
    r = subprocess.run([str(venv / "bin" / "pip"), "list", "--format=json"], capture_output=True, text=True,
                       check=True)
    installed = {p["name"].lower() for p in json.loads(r.stdout)}
    assert "orac" in installed and {"python-can", "canopen", "eclipse-zenoh"} <= installed, sorted(installed)
    assert not installed & set(NOT_ON_THE_BOAT), sorted(installed & set(NOT_ON_THE_BOAT))
    if "matplotlib" in installed:
        show = subprocess.run([str(venv / "bin" / "pip"), "show", "matplotlib"], capture_output=True, text=True,
                              check=True).stdout
        required_by = next(line.split(":", 1)[1].strip() for line in show.splitlines()
                           if line.startswith("Required-by:"))  # fmt: skip
        assert required_by == MATPLOTLIB_ONLY_FOR, required_by


def test_orac_gateway_check_runs_there(venv: Path, tmp_path: Path) -> None:
    r = subprocess.run([str(venv / "bin" / "orac"), "gateway", "--config", str(BOAT_FILE), "--check"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "OK, boat nzl-m1x" in r.stdout and "CAN bus load" in r.stdout, r.stdout
    # what the gateway command imports, and nothing of the shore's, the simulator's or a plot's
    probe = ("import sys\nfrom orac import cli\nfrom orac.gateway import cli as gateway_cli, session\n"
             "print(sorted(m for m in ('matplotlib', 'duckdb', 'psycopg', 'garmin_fit_sdk', 'orac.sim', "
             "'orac.shore', 'orac.instruments') if m in sys.modules))\n")
    r = subprocess.run([str(venv / "bin" / "python"), "-c", probe], capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stdout + r.stderr


def test_a_shore_command_there_says_what_to_install(venv: Path, tmp_path: Path) -> None:
    r = subprocess.run([str(venv / "bin" / "orac"), "store", "sessions", str(tmp_path)], capture_output=True,
                       text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 2
    assert "No module named 'duckdb'" in r.stderr and "orac[shore]" in r.stderr, r.stderr
