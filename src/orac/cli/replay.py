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

from orac import sandbox
from orac.gateway.recorder import raw_frames, read_log, repair_raw_log


def replay(log: Path, interface: str, channel: str, realtime: bool = True, by_channel: bool = False) -> int:
    """Send every frame of ``log`` (a log file, or a session directory: all its segments); with ``realtime``,
    at the recorded intervals. ``by_channel``: each frame onto the interface it was recorded on (a boat on
    two buses, docs/bus.md), else every frame onto ``channel``. Returns frames sent."""
    if log.suffix == ".log":
        repair_raw_log(log)  # a crash may have left half a line
    sent = 0
    buses: dict[str, can.BusABC] = {}
    try:
        buses[channel] = can.Bus(interface=interface, channel=channel)
        messages: Iterable[can.Message] = raw_frames(log) if log.is_dir() else read_log(log)
        for msg in can.MessageSync(messages, timestamps=True, gap=0.0) if realtime else messages:
            target = msg.channel if by_channel and isinstance(msg.channel, str) and msg.channel else channel
            bus = buses.get(target)
            if bus is None:
                bus = buses[target] = can.Bus(interface=interface, channel=target)
            bus.send(msg)
            sent += 1
    finally:
        for bus in buses.values():
            bus.shutdown()
    return sent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac replay", description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("log", type=Path,
                        help="a candump log (.log, .log.bz2, .log.gz) or a session directory (all its segments)")
    parser.add_argument("--iface", default="vcan0", help="SocketCAN channel (default vcan0)")
    parser.add_argument("--interface", default="socketcan", help="python-can interface (default socketcan)")
    parser.add_argument("--fast", action="store_true", help="as fast as possible instead of the recorded timing")
    parser.add_argument("--by-channel", action="store_true",
                        help="each frame onto the interface it was recorded on (a boat on two buses: vcan0, vcan1)")
    args = parser.parse_args(argv)
    if not args.log.exists():
        print(f"orac replay: {args.log}: no such file", file=sys.stderr)
        return 2
    if args.interface == "socketcan" and args.iface.startswith("vcan") and not (
            sandbox.in_sandbox() or sandbox.native_vcan(args.iface)):
        return sandbox.run([sys.executable, "-m", "orac.cli", "replay", *(argv or sys.argv[2:])])
    sent = replay(args.log, args.interface, args.iface, realtime=not args.fast, by_channel=args.by_channel)
    print(f"replayed {sent} frames from {args.log} onto {'their recorded channels' if args.by_channel else args.iface}")
    return 0
