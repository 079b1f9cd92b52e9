"""Several nodes in one host process (orac-node-multi) behave as the same nodes one process each."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.integration


def test_nodes_in_one_process_match_one_process_each() -> None:
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "orac"), "sandbox", "--", str(ROOT / ".venv" / "bin" / "python"),
                        str(ROOT / "tests" / "integration" / "multi_check.py")], capture_output=True, text=True,
                       timeout=300, cwd=ROOT)  # fmt: skip
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "all passed" in r.stdout
