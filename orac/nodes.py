"""The host builds of the C nodes, and ``orac node KIND``."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from orac import sandbox
from protocol.generated import BY_KIND

ROOT = Path(__file__).resolve().parent.parent
# The node executables in build/host/bin carry UBSan only: AddressSanitizer's shadow memory does
# not fit the address space of a User-Mode Linux process. The unit tests run with ASan too.
BIN_DIR = Path(os.environ.get("ORAC_NODE_BIN", ROOT / "build" / "host" / "bin"))
# Each node's non-volatile storage (0x1010 "save" writes it; it is read at every start), one file per
# kind and node id, so calibration stored over SDO survives the process being restarted.
NV_DIR = Path(os.environ.get("ORAC_NODE_NV_DIR", ROOT / "build" / "host" / "nv"))


def nv_path(kind: str, node_id: int) -> Path:
    """Where ``orac node KIND --node-id N`` keeps its stored parameters."""
    return NV_DIR / f"{kind}-{node_id}.nv"


class NodeBinaryMissing(FileNotFoundError):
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


def main(args: argparse.Namespace) -> int:
    try:
        node_id = args.node_id if args.node_id is not None else BY_KIND[args.kind].default_node_id
        nv = nv_path(args.kind, node_id)
        nv.parent.mkdir(parents=True, exist_ok=True)
        cmd = command(args.kind, node_id, args.iface, Path(args.stimulus) if args.stimulus else None, nv)
    except (KeyError, NodeBinaryMissing) as exc:
        print(f"orac node: {exc.args[0]}", file=sys.stderr)
        return 2
    if args.iface == "vcan0" and not (sandbox.in_sandbox() or sandbox.native_vcan()):
        print("orac node: no vcan0 here; running the node inside User-Mode Linux", file=sys.stderr)
        return sandbox.run(cmd)
    return subprocess.run(cmd, check=False).returncode
