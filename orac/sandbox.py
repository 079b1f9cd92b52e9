"""Run a command where SocketCAN ``vcan0`` exists and is up.

Natively when the kernel has (or can load) vcan; otherwise inside User-Mode
Linux (Debian's ``user-mode-linux``) booted with the host's own file system
as root, as DESIGN.md §9 describes. The command's exit status, standard
output and standard error come back unchanged (output is streamed while it
runs); standard input is not forwarded into User-Mode Linux.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

from protocol.errors import OracError

UML_KERNEL = "linux.uml"
ROOT = Path(__file__).resolve().parents[1]
# ptrace() wrapper preloaded into linux.uml so that UML 6.1 boots on hosts with a larger XSAVE area
# than it makes room for (AMX); see its source. Built here on first use, beside the other builds.
XSTATE_SHIM_SOURCE = ROOT / "tools" / "uml-xstate" / "xstate_shim.c"
XSTATE_SHIM = ROOT / "build" / "uml" / "libxstate_shim.so"
UML_MODULES = Path("/usr/lib/uml/modules")
CAN_MODULES = (
    "net/can/can.ko",
    "net/can/can-raw.ko",
    "net/can/can-bcm.ko",
    "drivers/net/can/dev/can-dev.ko",
    "drivers/net/can/vcan.ko",
)
# Environment carried into the guest (its init starts with none).
ENV_KEEP = ("PATH", "HOME", "LANG", "LC_ALL", "TERM", "VIRTUAL_ENV", "PYTHONPATH", "PYTHONUNBUFFERED", "TMPDIR")
ENV_PREFIXES = ("ORAC_", "RUST_LOG", "ZENOH_")
SANDBOX_MARK = "ORAC_SANDBOX"  # set inside the guest: "uml"
# User-Mode Linux maps every guest page a guest process touches into that process's host twin as its own
# mapping, so a guest process of more than about 250 MB resident passes Linux's default limit of 65,530
# mappings per process and the guest kills it ("UML ran out of memory on the host side"; this is what
# killed the 600 s demo's evaluation at 350 MB). The host limit is raised to one mapping per guest page.
MAX_MAP_COUNT = Path("/proc/sys/vm/max_map_count")
# Lines of the guest's kernel log worth showing when the command dies by a signal.
KERNEL_LOG_MARKS = ("ran out of memory", "Out of memory", "oom-kill", "Killed process", "segfault", "BUG")


class SandboxError(OracError, RuntimeError):
    """Neither a native vcan0 nor User-Mode Linux is available."""


def _iface_up(name: str) -> bool:
    try:
        flags = int(Path(f"/sys/class/net/{name}/flags").read_text(), 16)
    except (OSError, ValueError):
        return False
    return bool(flags & 0x1)  # IFF_UP


def native_vcan(name: str = "vcan0") -> bool:
    """True when ``name`` exists and is up here, creating it when the kernel allows."""
    if _iface_up(name):
        return True
    if not Path(f"/sys/class/net/{name}").exists():
        if shutil.which("modprobe"):
            subprocess.run(["modprobe", "vcan"], capture_output=True, check=False)
        made = subprocess.run(["ip", "link", "add", "dev", name, "type", "vcan"], capture_output=True, check=False)
        if made.returncode != 0:
            return False
    subprocess.run(["ip", "link", "set", "up", name], capture_output=True, check=False)
    subprocess.run(["ip", "link", "set", "up", "lo"], capture_output=True, check=False)
    return _iface_up(name)


def uml_modules_dir() -> Path | None:
    """The UML kernel's module tree, or None when User-Mode Linux is not installed."""
    if shutil.which(UML_KERNEL) is None or not UML_MODULES.is_dir():
        return None
    versions = sorted(p for p in UML_MODULES.iterdir() if (p / "kernel" / CAN_MODULES[-1]).exists())
    return versions[-1] if versions else None


def xstate_shim() -> Path:
    """The preload library for linux.uml, compiled when missing or older than its source."""
    if XSTATE_SHIM.exists() and XSTATE_SHIM.stat().st_mtime >= XSTATE_SHIM_SOURCE.stat().st_mtime:
        return XSTATE_SHIM
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise SandboxError("no C compiler to build the User-Mode Linux ptrace shim (make deps installs one)")
    XSTATE_SHIM.parent.mkdir(parents=True, exist_ok=True)
    partial = XSTATE_SHIM.with_name(f".{XSTATE_SHIM.name}.{os.getpid()}")
    made = subprocess.run(
        [cc, "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared", "-o", str(partial),
         str(XSTATE_SHIM_SOURCE), "-ldl"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    if made.returncode != 0:
        partial.unlink(missing_ok=True)
        raise SandboxError(f"building {XSTATE_SHIM_SOURCE.name} failed:\n{made.stderr[-2000:]}")
    partial.replace(XSTATE_SHIM)  # atomic: concurrent sandboxes never load half a file
    return XSTATE_SHIM


def ensure_map_count(memory_mb: int) -> str | None:
    """Raise the host's vm.max_map_count to one mapping per guest page; a warning when it cannot."""
    need = memory_mb * 256 + 65536
    try:
        have = int(MAX_MAP_COUNT.read_text())
    except (OSError, ValueError):
        return None  # not Linux's /proc: nothing to do
    if have >= need:
        return None
    try:
        MAX_MAP_COUNT.write_text(f"{need}\n")
    except OSError:
        return (f"vm.max_map_count is {have} and cannot be raised here (not root?): a process inside User-Mode "
                f"Linux larger than about {have // 256} MB will be killed; run `sysctl -w "
                f"vm.max_map_count={need}` as root")
    return None


def kernel_log_excerpt(text: str, limit: int = 12) -> list[str]:
    """The lines of a guest kernel log that say why a process died."""
    return [line.strip() for line in text.splitlines() if any(m in line for m in KERNEL_LOG_MARKS)][-limit:]


def _init_script(work: Path, argv: Sequence[str], modules: Path) -> str:
    env_lines = []
    for key, value in os.environ.items():
        if key in ENV_KEEP or key.startswith(ENV_PREFIXES):
            env_lines.append(f"export {key}={shlex.quote(value)}")
    inserts = "\n".join(f"insmod {modules}/kernel/{m} || fail 'cannot load {m}'" for m in CAN_MODULES)
    cmd = " ".join(shlex.quote(a) for a in argv)
    return f"""#!/bin/sh
# generated by orac.sandbox: init of a User-Mode Linux guest with vcan0
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
fail() {{ echo "orac sandbox: $1" >> {work}/err; echo 125 > {work}/rc; sync; halt -f; }}
mount -t proc proc /proc
mount -t sysfs sys /sys
mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm
{inserts}
ip link add dev vcan0 type vcan || fail 'cannot create vcan0'
ip link set up vcan0
ip link set up lo
{chr(10).join(env_lines)}
export PATH={shlex.quote(os.environ.get("PATH", ""))}:/usr/sbin:/sbin
export {SANDBOX_MARK}=uml
cd {shlex.quote(os.getcwd())} || fail 'cannot enter {os.getcwd()}'
{cmd} >> {work}/out 2>> {work}/err < /dev/null
rc=$?
[ $rc -ge 128 ] && dmesg > {work}/dmesg 2>&1
echo $rc > {work}/rc.tmp
sync
mv {work}/rc.tmp {work}/rc
sync
halt -f
"""


def _follow(path: Path, sink: BinaryIO, done: threading.Event, errors: list[BaseException]) -> None:
    """Copy what is appended to ``path`` into ``sink`` until ``done``, then the rest."""
    try:
        while not path.exists() and not done.is_set():
            time.sleep(0.05)
        with path.open("rb") as fh:
            while True:
                chunk = fh.read(65536)
                if chunk:
                    sink.write(chunk)
                    sink.flush()
                    continue
                if done.is_set():
                    rest = fh.read()
                    if rest:
                        sink.write(rest)
                        sink.flush()
                    return
                time.sleep(0.05)
    except BaseException as exc:  # reported by the caller: a follower must not die silently
        errors.append(exc)


def run_in_uml(argv: Sequence[str], memory_mb: int = 8192) -> int:
    """Boot User-Mode Linux with vcan0, run ``argv`` there and return its exit status."""
    modules = uml_modules_dir()
    if modules is None:
        raise SandboxError(
            "this kernel has no vcan and User-Mode Linux is not installed: "
            "install Debian's user-mode-linux and kmod (make deps does), or run on a kernel with vcan"
        )
    warning = ensure_map_count(memory_mb)
    if warning:
        print(f"orac sandbox: {warning}", file=sys.stderr)
    work = Path(tempfile.mkdtemp(prefix="orac-sandbox-"))
    try:
        init = work / "init"
        init.write_text(_init_script(work, argv, modules))
        init.chmod(0o755)
        (work / "out").touch()
        (work / "err").touch()
        cmd = [
            UML_KERNEL,
            f"mem={memory_mb}M",
            "root=/dev/root",
            "rootfstype=hostfs",
            "rootflags=/",
            "rw",
            f"init={init}",
            "con=null",
            "con0=null",
            "quiet",
        ]
        done = threading.Event()
        errors: list[BaseException] = []
        followers = [
            threading.Thread(target=_follow, args=(work / "out", sys.stdout.buffer, done, errors), daemon=True),
            threading.Thread(target=_follow, args=(work / "err", sys.stderr.buffer, done, errors), daemon=True),
        ]
        for f in followers:
            f.start()
        log = work / "kernel.log"
        env = dict(os.environ, LD_PRELOAD=str(xstate_shim()))
        with log.open("wb") as kernel_log:
            proc = subprocess.Popen(
                cmd, stdout=kernel_log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env
            )
            try:
                proc.wait()
            except KeyboardInterrupt:
                proc.kill()
                proc.wait()
                raise
            finally:
                done.set()
                for f in followers:
                    f.join(timeout=10)
        if errors:
            raise SandboxError(f"lost the command's output: {errors[0]!r}")
        rc_file = work / "rc"
        if not rc_file.exists():
            tail = log.read_text(errors="replace")[-2000:]
            raise SandboxError(f"User-Mode Linux ended (status {proc.returncode}) before the command did:\n{tail}")
        rc = int(rc_file.read_text().strip() or "125")
        dmesg = work / "dmesg"
        if rc >= 128 and dmesg.exists():
            lines = kernel_log_excerpt(dmesg.read_text(errors="replace"))
            said = ("; the guest's kernel log says:\n  " + "\n  ".join(lines)) if lines else ""
            print(f"orac sandbox: the command was killed by signal {rc - 128}{said}", file=sys.stderr)
        return rc
    finally:
        shutil.rmtree(work, ignore_errors=True)


def in_sandbox() -> bool:
    """True inside a guest this module booted."""
    return os.environ.get(SANDBOX_MARK) == "uml"


def run(argv: Sequence[str]) -> int:
    """Run ``argv`` with vcan0 up, natively if possible, else in User-Mode Linux."""
    if not argv:
        raise SandboxError("no command given: orac sandbox -- CMD [ARGS...]")
    if in_sandbox() or native_vcan():
        try:
            return subprocess.run(list(argv), check=False).returncode
        except FileNotFoundError:
            print(f"orac sandbox: command not found: {argv[0]}", file=sys.stderr)
            return 127
    return run_in_uml(argv)
