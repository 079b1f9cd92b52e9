"""One SYNC counter on two buses (docs/bus.md): the gateway's SyncGroup on vcan0 and vcan1 in the sandbox."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.integration


def test_one_sync_counter_drives_two_buses() -> None:
    from orac import sandbox

    if sandbox.native_vcan() and not Path("/sys/class/net/vcan1").exists():
        pytest.skip("native vcan0 without vcan1 (ip link add dev vcan1 type vcan)")
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "orac"), "sandbox", "--", str(ROOT / ".venv" / "bin" / "python"),
                        str(ROOT / "tests" / "integration" / "two_bus_check.py")], capture_output=True, text=True,
                       timeout=300, cwd=ROOT)  # fmt: skip
    print(r.stdout)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "all passed" in r.stdout
