"""The host builds of the C nodes, their firmware images in QEMU, and ``orac node KIND``.

``--target qemu`` runs the node's firmware image (``build/m4f/bin/orac-KIND-qemu.elf``, the
STM32F405 code with the emulator port, ``nodes/ports/stm32f405/main_qemu.c``) on QEMU's
netduinoplus2. QEMU has no CAN controller there: the image speaks SLCAN on USART1, which QEMU
serves on a loopback TCP port; ``orac.sandbox.slcan_bridge`` connects to it and bridges it to the SocketCAN
interface, one thread per direction (each the only reader of its side; a failure in either ends
the bridge with a message and status 1), with the image's acceptance filter on the SocketCAN side.
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import FrameType
from typing import Any

from orac import sandbox
from orac.protocol.errors import OracError
from orac.protocol.generated import BY_KIND
from orac.repo import ROOT

# The node executables in build/host/bin carry UBSan only: AddressSanitizer's shadow memory does
# not fit the address space of a User-Mode Linux process. The unit tests run with ASan too.
BIN_DIR = Path(os.environ.get("ORAC_NODE_BIN", ROOT / "build" / "host" / "bin"))
# Each node's non-volatile storage (0x1010 "save" writes it; it is read at every start), one file per
# kind and node id, so calibration stored over SDO survives the process being restarted.
NV_DIR = Path(os.environ.get("ORAC_NODE_NV_DIR", ROOT / "build" / "host" / "nv"))


def nv_path(kind: str, node_id: int) -> Path:
    """Where ``orac node KIND --node-id N`` keeps its stored parameters."""
    return NV_DIR / f"{kind}-{node_id}.nv"


class NodeBinaryMissing(OracError, FileNotFoundError):
    pass


def binary(kind: str) -> Path:
    """Path of the host-built node of ``kind``; a clear error when it is not built."""
    if kind not in BY_KIND:
        raise KeyError(f"unknown node kind {kind!r}; known: {', '.join(sorted(BY_KIND))}")
    path = BIN_DIR / f"orac-node-{kind}"
    if not path.exists():
        raise NodeBinaryMissing(f"{path} is not built: run `make build`")
    return path


def command(kind: str, node_id: int, iface: str = "vcan0", stimulus: Path | None = None,
            nv: Path | None = None) -> list[str]:
    cmd = [str(binary(kind)), "--iface", iface, "--node-id", str(node_id)]
    if stimulus is not None:
        cmd += ["--stimulus", str(stimulus)]
    if nv is not None:
        cmd += ["--nv", str(nv)]
    return cmd


NodeSpec = tuple[str, int, Path | None, Path | None]  # kind, node id, stimulus, NV file


def grouped_commands(specs: Sequence[NodeSpec], iface: str = "vcan0") -> list[list[str]]:
    """``orac-node-multi`` commands running the nodes ``specs`` (kind, node id, stimulus, NV file) in as few
    processes as they fit: at most one node of each kind per process (the generated object dictionary is one
    per kind), the n-th node of each kind in the n-th process, so a rower's nodes share one."""
    multi = BIN_DIR / "orac-node-multi"
    if not multi.exists():
        raise NodeBinaryMissing(f"{multi} is not built: run `make build`")
    groups: list[list[str]] = []
    seen: dict[str, int] = {}
    for kind, node_id, stimulus, nv in specs:
        binary(kind)
        index = seen.get(kind, 0)
        seen[kind] = index + 1
        while len(groups) <= index:
            groups.append([str(multi), "--iface", iface])
        groups[index] += ["--node", f"{kind}:{node_id}"]
        if stimulus is not None:
            groups[index] += ["--stimulus", str(stimulus)]
        if nv is not None:
            groups[index] += ["--nv", str(nv)]
    return groups


QEMU_BIN_DIR = Path(os.environ.get("ORAC_FIRMWARE_BIN", ROOT / "build" / "m4f" / "bin"))
QEMU = "qemu-system-arm"


def qemu_image(kind: str) -> Path:
    """The emulator image of ``kind``; a clear error when it is not built."""
    if kind not in BY_KIND:
        raise KeyError(f"unknown node kind {kind!r}; known: {', '.join(sorted(BY_KIND))}")
    path = QEMU_BIN_DIR / f"orac-{kind}-qemu.elf"
    if not path.exists():
        raise NodeBinaryMissing(f"{path} is not built: run `make firmware`")
    return path


def qemu_command(kind: str, node_id: int, port: int, stimulus: Path | None = None,
                 nv: Path | None = None) -> list[str]:
    """QEMU running the image, USART1 a TCP server on 127.0.0.1:port (the guest waits for the bridge)."""
    words = ["orac", "--node-id", str(node_id)]
    if stimulus is not None:
        words += ["--stimulus", str(Path(stimulus).resolve())]
    if nv is not None:
        words += ["--nv", str(Path(nv).resolve())]
    for word in words:
        if " " in word:
            raise ValueError(f"the emulator's command line cannot carry a space: {word!r}")
    semihosting = "enable=on,target=native," + ",".join("arg=" + w.replace(",", ",,") for w in words)
    return [QEMU, "-M", "netduinoplus2", "-nographic", "-monitor", "none", "-semihosting-config", semihosting,
            "-serial", f"tcp:127.0.0.1:{port},server=on,wait=on,nodelay=on", "-kernel", str(qemu_image(kind))]


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def run_qemu(kind: str, node_id: int, iface: str = "vcan0", stimulus: Path | None = None,
             nv: Path | None = None, ready: threading.Event | None = None,
             stop: threading.Event | None = None) -> int:
    """Run the emulated node bridged to ``iface`` until ``stop``, SIGINT/SIGTERM, or QEMU ends.

    Inside a User-Mode Linux sandbox QEMU runs on the host, its line carried in over one of the
    guest's serial lines (src/orac/sandbox/emulator_lines.py: a byte of the USART costs 7-20 times less there).
    The CAN side is opened first: the image runs from the moment its line is connected, and its
    boot-up frame and timers must not wait for python-can's import (most of a second in UML)."""
    import can

    import orac.sandbox.slcan_bridge  # noqa: F401  (before the image runs: see above)
    from orac.sandbox import emulator_lines

    stop = stop if stop is not None else threading.Event()
    lines = emulator_lines.available()
    can_bus = can.Bus(interface="socketcan", channel=iface)
    try:
        if not lines:
            return _run_local_qemu(kind, node_id, can_bus, stimulus, nv, ready, stop)
        try:
            line = emulator_lines.claim(kind, node_id, stimulus, nv, lines)
        except (emulator_lines.LineError, OSError) as exc:
            print(f"orac node: {exc}", file=sys.stderr)
            return 1
        try:
            return _bridge_until_end(line, line.poll, can_bus, ready, stop, line.end)
        finally:
            line.close()
    finally:
        can_bus.shutdown()


def _bridge_until_end(line: Any, poll: Callable[[], int | None], can_bus: Any, ready: threading.Event | None,
                      stop: threading.Event, end: Callable[[], None]) -> int:
    from orac.sandbox.slcan_bridge import SlcanBridge

    bridge = SlcanBridge(line, can_bus, stop)
    bridge.start()
    if ready is not None:
        ready.set()
    while not stop.is_set() and poll() is None:
        stop.wait(0.1)
    stop.set()
    status = poll()  # None: still running, ended here on purpose
    end()  # first: its line closes, so neither bridge thread stays blocked on it
    bridge.join(2.0)
    if bridge.failures:
        print("orac node: the bridge failed: " + "; ".join(bridge.failures), file=sys.stderr)
        return 1
    if status is not None and status != 0:
        print(f"orac node: QEMU ended with status {status}", file=sys.stderr)
        return 1
    return 0


def _run_local_qemu(kind: str, node_id: int, can_bus: Any, stimulus: Path | None, nv: Path | None,
                    ready: threading.Event | None, stop: threading.Event) -> int:
    port = _free_port()
    qemu = subprocess.Popen(qemu_command(kind, node_id, port, stimulus, nv), stdin=subprocess.DEVNULL)
    line: socket.socket | None = None
    try:
        deadline = time.monotonic() + 20.0
        while line is None:
            try:
                line = socket.create_connection(("127.0.0.1", port), timeout=1.0)
            except OSError:
                if qemu.poll() is not None or time.monotonic() > deadline:
                    print(f"orac node: QEMU did not open its serial port (status {qemu.poll()})", file=sys.stderr)
                    return 1
                time.sleep(0.05)
        return _bridge_until_end(line, qemu.poll, can_bus, ready, stop, lambda: _end_qemu(qemu))
    finally:
        _end_qemu(qemu)
        if line is not None:
            line.close()


def _end_qemu(qemu: subprocess.Popen[bytes]) -> None:
    if qemu.poll() is None:
        qemu.terminate()
        try:
            qemu.wait(5.0)
        except subprocess.TimeoutExpired:
            qemu.kill()
            qemu.wait()


def _main_qemu(args: argparse.Namespace, node_id: int, nv: Path | None) -> int:
    try:
        qemu_image(args.kind)
    except (KeyError, NodeBinaryMissing) as exc:
        print(f"orac node: {exc.args[0]}", file=sys.stderr)
        return 2
    if args.iface == "vcan0" and not (sandbox.in_sandbox() or sandbox.native_vcan()):
        print("orac node: no vcan0 here; running the emulator and its bridge inside User-Mode Linux",
              file=sys.stderr)
        cmd = [sys.executable, "-m", "orac.cli", "node", args.kind, "--target", "qemu", "--node-id", str(node_id),
               "--iface", args.iface]
        if args.stimulus:
            cmd += ["--stimulus", str(Path(args.stimulus).resolve())]
        cmd += ["--nv", str(nv.resolve()) if nv is not None else "none"]
        return sandbox.run(cmd)
    stop = threading.Event()

    def on_signal(signum: int, frame: FrameType | None) -> None:
        stop.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    return run_qemu(args.kind, node_id, args.iface, Path(args.stimulus) if args.stimulus else None, nv, stop=stop)


def main(args: argparse.Namespace) -> int:
    if getattr(args, "target", "host") == "qemu":
        try:
            node_id = args.node_id if args.node_id is not None else BY_KIND[args.kind].default_node_id
        except KeyError:
            print(f"orac node: unknown node kind {args.kind!r}; known: {', '.join(sorted(BY_KIND))}",
                  file=sys.stderr)
            return 2
        nv: Path | None = nv_path(args.kind, node_id).with_suffix(".qemu.nv")
        if getattr(args, "nv", None):
            nv = None if args.nv == "none" else Path(args.nv)
        if nv is not None:
            nv.parent.mkdir(parents=True, exist_ok=True)
        return _main_qemu(args, node_id, nv)
    try:
        node_id = args.node_id if args.node_id is not None else BY_KIND[args.kind].default_node_id
        host_nv: Path | None = nv_path(args.kind, node_id)
        if getattr(args, "nv", None):
            host_nv = None if args.nv == "none" else Path(args.nv)
        if host_nv is not None:
            host_nv.parent.mkdir(parents=True, exist_ok=True)
        cmd = command(args.kind, node_id, args.iface, Path(args.stimulus) if args.stimulus else None, host_nv)
    except (KeyError, NodeBinaryMissing) as exc:
        print(f"orac node: {exc.args[0]}", file=sys.stderr)
        return 2
    if args.iface == "vcan0" and not (sandbox.in_sandbox() or sandbox.native_vcan()):
        print("orac node: no vcan0 here; running the node inside User-Mode Linux", file=sys.stderr)
        return sandbox.run(cmd)
    return subprocess.run(cmd, check=False).returncode
