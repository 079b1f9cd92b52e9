"""CANopenNode's own master against an ORAC node on vcan0: the same commands to the host build and the image.

The master is CANopenLinux's ``canopend`` (CANopenNode's Linux device, C), driven through its CiA 309-3 ASCII
gateway on a TCP port. It is not installable from a package registry, so it is not part of ``make test``: build
it from CANopenLinux's and CANopenNode's sources with CANopenLinux's own Makefile and pass its path. Run inside
the sandbox (nodes/README.md, "A CANopenNode master"):

    .venv/bin/orac sandbox -- .venv/bin/python tests/peers/canopennode_master.py --canopend PATH host OUT.json
    .venv/bin/orac sandbox -- .venv/bin/python tests/peers/canopennode_master.py --canopend PATH qemu OUT.json

Each answer is printed and written with its round-trip time; ``--compare A.json B.json`` prints the commands
whose answers differ.
"""

from __future__ import annotations

import argparse
import json
import os
import select
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import can

ROOT = Path(__file__).resolve().parents[2]
NODE = 5
PORT = 60000

# SDO uploads and downloads (expedited, segmented, block upload), aborts, NMT; "#hb XX" waits for the heartbeat
# that reports state XX, "#boot" for a boot-up frame
COMMANDS = [
    "set sdo_timeout 3000",
    "5 r 0x1000 0 x32", "5 r 0x1001 0 x8",
    "5 r 0x1008 0 vs",  # segmented upload
    "5 r 0x1009 0 vs",
    "5 r 0x1018 0 u8", "5 r 0x1018 1 x32", "5 r 0x1018 2 x32", "5 r 0x1018 3 x32",
    "5 r 0x1017 0 u16", "5 w 0x1017 0 u16 250", "5 r 0x1017 0 u16",
    "5 w 0x1017 0 u8 5",  # wrong length
    "5 w 0x1000 0 u32 1",  # read-only
    "5 r 0x2FFF 0 u8",  # no such object
    "5 r 0x1018 9 u32",  # no such sub-index
    "5 r 0x2100 1 r32", "5 w 0x2100 1 r32 0.00025", "5 r 0x2100 1 r32",
    "5 w 0x2100 1 r32 5.0",  # above the high limit
    "5 r 0x1400 1 x32", "5 r 0x1800 1 x32", "5 r 0x1A00 0 u8", "5 r 0x1A00 1 x32",
    "set sdo_block 1",
    "5 r 0x1008 0 vs",  # block upload initiated (the server may switch protocol below 21 bytes)
    "5 r 0x1018 1 x32",
    "5 w 0x2100 1 r32 0.0001",  # the client itself sends 21 bytes or fewer expedited
    "5 r 0x2100 1 r32",
    "set sdo_block 0",
    "5 start", "#hb 05", "5 stop", "#hb 04", "5 preop", "#hb 7f",
    "5 reset comm", "#boot",
    "5 r 0x1017 0 u16",  # reset communication restores the communication area
    "5 reset node", "#boot",
    "5 r 0x2100 1 r32",
]


def start_node(target: str) -> subprocess.Popen[bytes]:
    if target == "qemu":
        cmd = [str(ROOT / ".venv" / "bin" / "python"), "-m", "orac.cli", "node", "seat", "--target", "qemu",
               "--iface", "vcan0", "--node-id", str(NODE), "--nv", "none"]
    else:
        cmd = [str(ROOT / "build" / "host" / "bin" / "orac-node-seat"), "--iface", "vcan0", "--node-id", str(NODE)]
    return subprocess.Popen(cmd, cwd=ROOT, start_new_session=True)


class Gateway:
    """canopend's ASCII gateway on TCP: one command, one answer, by sequence number."""

    def __init__(self, canopend: Path, store: Path) -> None:
        self.err = open(store / "canopend-stderr.txt", "w")  # closed in close()
        self.proc = subprocess.Popen([str(canopend), "vcan0", "-i", "1", "-c", f"tcp-{PORT}", "-s", f"{store}/"],
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self.err, cwd=store)
        end = time.monotonic() + 10
        while True:
            try:
                self.sock = socket.create_connection(("127.0.0.1", PORT), timeout=10)
                break
            except OSError:
                if time.monotonic() > end:
                    raise
                time.sleep(0.2)
        self.buf = b""
        self.seq = 0

    def ask(self, command: str, timeout: float = 10.0) -> str:
        self.seq += 1
        tag = f"[{self.seq}]"
        self.sock.sendall(f"{tag} {command}\r\n".encode())
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            while b"\r\n" in self.buf:
                line, self.buf = self.buf.split(b"\r\n", 1)
                text = line.decode(errors="replace")
                if text.startswith(tag):
                    return text[len(tag):].strip()
            if select.select([self.sock], [], [], 0.1)[0]:
                self.buf += self.sock.recv(4096)
        return "TIMEOUT"

    def close(self) -> None:
        self.sock.close()
        self.proc.terminate()
        try:
            self.proc.wait(5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.err.close()


def heartbeat(bus: can.BusABC, state: int | None, timeout: float = 5.0) -> str:
    end = time.monotonic() + timeout
    seen: list[str] = []
    while time.monotonic() < end:
        m = bus.recv(0.2)
        if m is None or m.arbitration_id != 0x700 + NODE:
            continue
        seen.append(bytes(m.data).hex())
        if state is None and bytes(m.data) == b"\x00":
            return "boot-up"
        if state is not None and m.data[0] == state:
            return f"state {state:02x}"
    return f"not seen (last {seen[-3:]})"


def run(target: str, canopend: Path, out: Path) -> None:
    bus = can.Bus(interface="socketcan", channel="vcan0")
    node = start_node(target)
    try:
        start = time.monotonic()
        boot = None
        while boot is None and time.monotonic() - start < 60:
            m = bus.recv(0.5)
            if m is not None and m.arbitration_id == 0x700 + NODE and bytes(m.data) == b"\x00":
                boot = time.monotonic() - start
        if boot is None:
            raise SystemExit(f"{target}: no boot-up from node {NODE} within 60 s")
        with tempfile.TemporaryDirectory() as store:
            gateway = Gateway(canopend, Path(store))
            results: list[dict[str, object]] = []
            try:
                for command in COMMANDS:
                    if command.startswith("#hb"):
                        results.append({"command": command, "answer": heartbeat(bus, int(command.split()[1], 16))})
                    elif command == "#boot":
                        results.append({"command": command, "answer": heartbeat(bus, None)})
                    else:
                        t = time.monotonic()
                        answer = gateway.ask(command)
                        results.append({"command": command, "answer": answer,
                                        "ms": round((time.monotonic() - t) * 1000, 1)})
                    print(target, results[-1], flush=True)
            finally:
                gateway.close()
        out.write_text(json.dumps({"target": target, "boot_s": boot, "results": results}, indent=1))
    finally:
        os.killpg(node.pid, 15)
        node.wait(30)
        bus.shutdown()


def compare(a: Path, b: Path) -> int:
    ra, rb = (json.loads(p.read_text())["results"] for p in (a, b))
    differ = [(x["command"], x["answer"], y["answer"]) for x, y in zip(ra, rb, strict=True)
              if x["answer"] != y["answer"]]
    for d in differ:
        print("differs:", *d)
    print(f"{len(ra) - len(differ)} of {len(ra)} answers equal")
    return 1 if differ else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--canopend", type=Path, help="CANopenLinux's canopend executable")
    parser.add_argument("--compare", nargs=2, type=Path, metavar=("A", "B"))
    parser.add_argument("target", nargs="?", choices=("host", "qemu"))
    parser.add_argument("out", nargs="?", type=Path)
    args = parser.parse_args()
    if args.compare:
        return compare(*args.compare)
    if args.canopend is None or args.target is None or args.out is None:
        parser.error("give --canopend PATH, the target and the output file (or --compare A B)")
    if not args.canopend.exists():
        parser.error(f"{args.canopend}: no such file (build CANopenLinux first)")
    run(args.target, args.canopend, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
