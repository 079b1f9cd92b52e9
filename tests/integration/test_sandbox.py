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


def test_guest_threads_keep_their_own_avx512_registers(tmp_path: Path) -> None:
    """The ptrace shim that lets UML boot on AMX hosts (tools/uml-xstate) must not mix threads' vector state."""
    from orac import sandbox
    from orac.repo import ROOT

    if sandbox.native_vcan():
        pytest.skip("vcan is native here: no User-Mode Linux, no shim")
    src = ROOT / "tools" / "uml-xstate" / "xstate_check.c"
    exe = tmp_path / "xstate_check"
    subprocess.run(["cc", "-O1", "-Wall", "-Wextra", "-Werror", "-pthread", "-o", str(exe), str(src)], check=True)
    r = subprocess.run([ORAC, "sandbox", "--", str(exe)], capture_output=True, text=True, timeout=180)
    if r.returncode == 77:
        pytest.skip(r.stdout.strip())
    assert r.returncode == 0, r.stdout + r.stderr
    assert "0 times" in r.stdout


def _forced(kind: str, *cmd: str, timeout: float = 180) -> subprocess.CompletedProcess[str]:
    import os

    env = dict(os.environ, ORAC_SANDBOX_KIND=kind)
    return subprocess.run([ORAC, "sandbox", "--", *cmd], capture_output=True, text=True, timeout=timeout, env=env)


def test_user_mode_linux_fallback_explicitly() -> None:
    """The fallback that always works, whatever this host would choose."""
    from orac import sandbox

    if sandbox.uml_modules_dir() is None:
        pytest.skip("User-Mode Linux is not installed")
    r = _forced("uml", "sh", "-c", "echo kind=$ORAC_SANDBOX; ip link show vcan0 >/dev/null && echo vcan0; exit 3")
    assert r.returncode == 3, r.stderr
    assert r.stdout.split() == ["kind=uml", "vcan0"]
    assert "running in User-Mode Linux" in r.stderr


def test_the_sandbox_says_which_kind_it_used() -> None:
    from orac import sandbox

    if sandbox.native_vcan():
        pytest.skip("vcan is native here")
    r = subprocess.run([ORAC, "sandbox", "--", "sh", "-c", "echo $ORAC_SANDBOX"], capture_output=True, text=True,
                       timeout=180)  # fmt: skip
    kind = r.stdout.strip()
    assert r.returncode == 0 and kind in ("kvm", "uml"), r.stderr
    said = "KVM" if kind == "kvm" else "User-Mode Linux"
    assert f"running in {said}" in r.stderr or f"running in a {said}" in r.stderr, r.stderr
    if kind == "uml":
        assert "KVM not used" in r.stderr  # and why


def test_qemu_guest_without_kvm_runs_a_command_on_vcan0() -> None:
    """The QEMU guest (the KVM sandbox's code) under TCG: every part but the accelerator, where KVM cannot boot."""
    import shutil

    from orac import sandbox

    if shutil.which(sandbox.QEMU_X86) is None or sandbox.guest_kernel() is None:
        pytest.skip("no qemu-system-x86 or Debian kernel with vcan (make deps installs both)")
    r = _forced("tcg", "sh", "-c", "echo kind=$ORAC_SANDBOX cpus=$(nproc); ip -details link show vcan0 | grep -c vcan; "
                "echo to-err >&2; exit 5", timeout=300)  # fmt: skip
    assert r.returncode == 5, r.stderr
    assert r.stdout.split() == ["kind=tcg", f"cpus={sandbox.guest_cpus()}", "2"]
    assert r.stderr.strip().endswith("to-err") and "TCG-emulated QEMU guest" in r.stderr


def test_kvm_guest_where_kvm_boots() -> None:
    from orac import sandbox

    ok, why = sandbox.kvm_usable()
    if not ok:
        pytest.skip(f"KVM not usable here: {why}")
    r = _forced("kvm", "sh", "-c", "echo kind=$ORAC_SANDBOX; nproc")
    assert r.returncode == 0 and r.stdout.split() == ["kind=kvm", str(sandbox.guest_cpus())], r.stderr


SCATTERED = """
import mmap
n = 300 * 256  # 300 MB of 4 KiB pages: more than Linux's default 65,530 mappings if each is its own
a, b = mmap.mmap(-1, n * 4096), mmap.mmap(-1, n * 4096)
for i in range(n):  # interleaved, so a's pages are never neighbours in the guest's physical memory
    a[i * 4096] = 1
    b[i * 4096] = 1
b.close()
print("survived")
"""


def test_a_large_guest_process_is_not_killed_for_host_mappings() -> None:
    """User-Mode Linux maps each guest page of a process into its host twin separately: with the host's
    default vm.max_map_count a 300 MB process of scattered pages is killed (the 600 s demo's evaluation was)."""
    import sys

    from orac import sandbox

    if sandbox.native_vcan():
        pytest.skip("vcan is native here: no User-Mode Linux")
    r = subprocess.run([ORAC, "sandbox", "--", sys.executable, "-c", SCATTERED],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "survived" in r.stdout, r.stdout + r.stderr
