"""The host-built seat node on a real vcan0 bus, checked frame by frame (nodes/tests/vcan_check.py)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.integration


def test_seat_node_speaks_canopen_on_vcan() -> None:
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "orac"), "sandbox", "--", str(ROOT / ".venv" / "bin" / "python"),
                        str(ROOT / "nodes" / "tests" / "vcan_check.py")], capture_output=True, text=True, timeout=180,
                       cwd=ROOT)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
