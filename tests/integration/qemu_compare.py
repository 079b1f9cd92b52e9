"""Run inside the sandbox: the host-built seat node and its emulated firmware on one vcan0, one stimulus.

Both nodes (host id 5, emulated id 6) take the same stimulus file, are started together and see the
same SYNCs; every TPDO of each is recorded by SYNC counter. Prints one JSON line: the SYNCs sent,
TPDOs received from each, how many payloads differ, the largest difference in each field, and the
emulator's frame rate over the run. ``python tests/integration/qemu_compare.py OUT_DIR [SYNCS] [PERIOD_S]``.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import threading
import time
from pathlib import Path

import can

ROOT = Path(__file__).resolve().parents[2]
HOST_ID, QEMU_ID = 5, 6


def write_stimulus(path: Path, records: int) -> None:
    # a rower's seat: 0.6 m stroke at 32 strokes/min, 0.05 mm counts, plus a slow drift
    lines = ["# seat stimulus for the host/emulator comparison", "encoder_counts"]
    for k in range(records):
        t = k * 0.01
        metres = 0.3 * (1.0 - math.cos(2 * math.pi * (32 / 60) * t)) + 0.001 * t
        lines.append(str(round(metres / 5e-5)))
    path.write_text("\n".join(lines) + "\n")


def main() -> int:
    out = Path(sys.argv[1])
    syncs = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    period = float(sys.argv[3]) if len(sys.argv) > 3 else 0.05
    out.mkdir(parents=True, exist_ok=True)
    stimulus = out / "seat-stimulus.csv"
    write_stimulus(stimulus, syncs + 50)
    bus = can.Bus(interface="socketcan", channel="vcan0")
    host = subprocess.Popen([str(ROOT / "build" / "host" / "bin" / "orac-node-seat"), "--iface", "vcan0",
                             "--node-id", str(HOST_ID), "--stimulus", str(stimulus)])
    qemu = subprocess.Popen([sys.executable, "-m", "orac.cli", "node", "seat", "--target", "qemu", "--node-id",
                             str(QEMU_ID), "--stimulus", str(stimulus), "--nv", "none"], cwd=ROOT)
    got: dict[int, dict[int, dict[int, bytes]]] = {HOST_ID: {}, QEMU_ID: {}}
    booted: set[int] = set()
    stop = threading.Event()
    qemu_frames = [0]
    first_last = [0.0, 0.0]

    def listen() -> None:
        counter_of_last_sync = 0
        while not stop.is_set():
            m = bus.recv(0.05)
            if m is None:
                continue
            cob = m.arbitration_id
            node = cob & 0x7F
            if cob & 0x780 == 0x700 and bytes(m.data) == b"\x00":
                booted.add(node)
            if node == QEMU_ID:
                qemu_frames[0] += 1
                first_last[1] = time.monotonic()
                if not first_last[0]:
                    first_last[0] = first_last[1]
            if cob & 0x780 in (0x180, 0x280) and node in got:
                data = bytes(m.data)
                counter = data[0] if cob & 0x780 == 0x180 else counter_of_last_sync
                got[node].setdefault(cob & 0x780, {})[counter] = data

    listener = threading.Thread(target=listen, daemon=True)
    listener.start()
    try:
        deadline = time.monotonic() + 60
        while booted != {HOST_ID, QEMU_ID} and time.monotonic() < deadline:
            time.sleep(0.1)
        if booted != {HOST_ID, QEMU_ID}:
            print(json.dumps({"error": f"boot-up seen from {sorted(booted)} only"}))
            return 1
        bus.send(can.Message(arbitration_id=0x000, data=[0x01, 0], is_extended_id=False))
        time.sleep(0.5)
        start = time.monotonic()
        for k in range(syncs):
            counter = k % 240 + 1
            bus.send(can.Message(arbitration_id=0x080, data=[counter], is_extended_id=False))
            time.sleep(max(0.0, start + (k + 1) * period - time.monotonic()))
        time.sleep(2.0)
    finally:
        stop.set()
        listener.join(2)
        host.terminate()
        qemu.terminate()
        host.wait(5)
        qemu.wait(10)
        bus.shutdown()
    tpdo1_host, tpdo1_qemu = got[HOST_ID].get(0x180, {}), got[QEMU_ID].get(0x180, {})
    common = sorted(set(tpdo1_host) & set(tpdo1_qemu))
    differ = [c for c in common if tpdo1_host[c] != tpdo1_qemu[c]]
    field_diff = [0, 0, 0]
    for c in common:
        for f in range(3):
            a = int.from_bytes(tpdo1_host[c][2 + 2 * f:4 + 2 * f], "little", signed=True)
            b = int.from_bytes(tpdo1_qemu[c][2 + 2 * f:4 + 2 * f], "little", signed=True)
            field_diff[f] = max(field_diff[f], abs(a - b))
    span = first_last[1] - first_last[0]
    print(json.dumps({"syncs": syncs, "period_s": period, "host_tpdo1": len(tpdo1_host),
                      "qemu_tpdo1": len(tpdo1_qemu), "common": len(common), "differ": len(differ),
                      "max_field_difference": field_diff, "qemu_frames": qemu_frames[0],
                      "qemu_frames_per_s": qemu_frames[0] / span if span > 0 else 0.0,
                      "first_differences": [[c, tpdo1_host[c].hex(), tpdo1_qemu[c].hex()] for c in differ[:5]]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
