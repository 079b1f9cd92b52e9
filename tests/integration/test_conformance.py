"""The CiA 301 conformance suite (tests/conformance) against the host-built node on a real vcan0 bus.

One User-Mode Linux boot runs the whole suite; its inner tests skip themselves where vcan0
is absent, so the normal (non-integration) pytest run does not need the sandbox.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.integration


def test_conformance_suite_passes_on_vcan() -> None:
    r = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "orac"), "sandbox", "--", str(ROOT / ".venv" / "bin" / "pytest"),
         str(ROOT / "tests" / "conformance"), "-p", "no:cacheprovider", "-q", "-x", "--no-header",
         "-o", "addopts="],
        capture_output=True, text=True, timeout=900, cwd=ROOT)
    tail = r.stdout[-4000:] + r.stderr[-2000:]
    assert r.returncode == 0, tail
    assert " passed" in r.stdout and "skipped" not in r.stdout.splitlines()[-1], tail
