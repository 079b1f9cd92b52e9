"""The QEMU guest's pieces that need no guest (src/orac/sandbox/__init__.py): its initramfs, module order, kind
choice."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from orac import sandbox


def test_initramfs_is_a_cpio_archive_busybox_reads(tmp_path: Path) -> None:
    busybox = next((b for b in sandbox.BUSYBOX if Path(b).exists()), None)
    if busybox is None:
        pytest.skip("no busybox (Debian's busybox-static)")
    archive = sandbox._cpio_newc([("bin", 0o40755, b""), ("bin/hello", 0o100755, b"#!/bin/sh\necho hi\n"),
                                  ("odd", 0o100644, b"x")])  # fmt: skip
    listing = subprocess.run([busybox, "cpio", "-t"], input=archive, capture_output=True, check=True)
    assert listing.stdout.decode().split() == ["bin", "bin/hello", "odd"]
    subprocess.run([busybox, "cpio", "-i", "-d"], input=archive, cwd=tmp_path, capture_output=True, check=True)
    assert (tmp_path / "bin" / "hello").read_bytes() == b"#!/bin/sh\necho hi\n"
    assert (tmp_path / "bin" / "hello").stat().st_mode & 0o111


def test_modules_come_after_what_they_need(tmp_path: Path) -> None:
    (tmp_path / "modules.dep").write_text(
        "kernel/fs/9p/9p.ko: kernel/net/9p/9pnet.ko kernel/fs/fscache/fscache.ko kernel/fs/netfs/netfs.ko\n"
        "kernel/fs/fscache/fscache.ko: kernel/fs/netfs/netfs.ko\n"
        "kernel/fs/netfs/netfs.ko:\n"
        "kernel/net/9p/9pnet.ko:\n"
        "kernel/net/9p/9pnet_virtio.ko: kernel/drivers/virtio/virtio.ko kernel/net/9p/9pnet.ko\n"
        "kernel/drivers/virtio/virtio.ko:\n")
    order = sandbox._module_order(tmp_path, ["9pnet_virtio", "9p"])
    assert len(order) == len(set(order)) == 6
    for module, needs in (("9p.ko", ("9pnet.ko", "fscache.ko", "netfs.ko")), ("fscache.ko", ("netfs.ko",)),
                          ("9pnet_virtio.ko", ("virtio.ko", "9pnet.ko"))):  # fmt: skip
        at = [Path(m).name for m in order].index(module)
        assert all([Path(m).name for m in order].index(n) < at for n in needs), order
    with pytest.raises(sandbox.SandboxError, match="no module vcan"):
        sandbox._module_order(tmp_path, ["vcan"])


def test_a_forced_kind_is_used_and_a_wrong_one_named(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(sandbox.KIND_VARIABLE, "uml")
    assert sandbox.choose() == ("uml", f"{sandbox.KIND_VARIABLE}=uml")
    monkeypatch.setenv(sandbox.KIND_VARIABLE, "docker")
    with pytest.raises(sandbox.SandboxError, match="choose one of kvm, uml, tcg"):
        sandbox.choose()
    monkeypatch.setenv(sandbox.SANDBOX_MARK, "kvm")
    assert sandbox.in_sandbox() and sandbox.kind_here() == "kvm"


def test_the_guest_kernel_is_debians_with_vcan() -> None:
    found = sandbox.guest_kernel()
    if found is None or shutil.which(sandbox.QEMU_X86) is None:
        pytest.skip("no Debian kernel with vcan or no qemu-system-x86 (make deps installs both)")
    image, tree = found
    assert image.name == f"vmlinuz-{tree.name}" and (tree / "kernel" / sandbox.CAN_MODULES[-1]).exists()
    assert sandbox.guest_initramfs(tree).stat().st_size > 500_000  # busybox and the 9p modules
