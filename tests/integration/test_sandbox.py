"""`orac sandbox` gives a command a vcan0 and returns its status and output unchanged."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ORAC = str(Path(__file__).resolve().parents[2] / ".venv" / "bin" / "orac")
pytestmark = pytest.mark.integration


def test_vcan0_exists_inside() -> None:
    r = subprocess.run([ORAC, "sandbox", "--", "ip", "-details", "link", "show", "vcan0"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "vcan" in r.stdout and "UP" in r.stdout


def test_exit_status_and_streams_pass_through() -> None:
    r = subprocess.run([ORAC, "sandbox", "--", "sh", "-c", "echo to-out; echo to-err >&2; exit 7"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 7
    assert r.stdout == "to-out\n"
    assert r.stderr.strip().endswith("to-err")


def test_no_command_is_a_clear_error() -> None:
    r = subprocess.run([ORAC, "sandbox"], capture_output=True, text=True, timeout=60)
    assert r.returncode != 0 and "no command given" in r.stderr
