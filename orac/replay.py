"""``orac replay LOG``: play a recorded raw CAN log back onto a bus.

Uses python-can's LogReader (candump ``-L``, ASC, BLF, ...) and MessageSync
(original timing, or scaled with ``--speed``). On ``vcan0`` without kernel
CAN support it runs inside ``orac sandbox``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path

import can

from gateway.recorder import raw_frames, read_log, repair_raw_log
from orac import sandbox


def replay(log: Path, interface: str, channel: str, realtime: bool = True) -> int:
    """Send every frame of ``log`` (a log file, or a session directory: all its segments); with ``realtime``,
    at the recorded intervals. Returns frames sent."""
    if log.suffix == ".log":
        repair_raw_log(log)  # a crash may have left half a line
    sent = 0
    with can.Bus(interface=interface, channel=channel) as bus:
        messages: Iterable[can.Message] = raw_frames(log) if log.is_dir() else read_log(log)
        for msg in can.MessageSync(messages, timestamps=True, gap=0.0) if realtime else messages:
            bus.send(msg)
            sent += 1
    return sent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac replay", description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("log", type=Path,
                        help="a candump log (.log, .log.bz2, .log.gz) or a session directory (all its segments)")
    parser.add_argument("--iface", default="vcan0", help="SocketCAN channel (default vcan0)")
    parser.add_argument("--interface", default="socketcan", help="python-can interface (default socketcan)")
    parser.add_argument("--fast", action="store_true", help="as fast as possible instead of the recorded timing")
    args = parser.parse_args(argv)
    if not args.log.exists():
        print(f"orac replay: {args.log}: no such file", file=sys.stderr)
        return 2
    if args.interface == "socketcan" and args.iface.startswith("vcan") and not (
            sandbox.in_sandbox() or sandbox.native_vcan(args.iface)):
        return sandbox.run([sys.executable, "-m", "orac.cli", "replay", *(argv or sys.argv[2:])])
    sent = replay(args.log, args.interface, args.iface, realtime=not args.fast)
    print(f"replayed {sent} frames from {args.log} onto {args.iface}")
    return 0
