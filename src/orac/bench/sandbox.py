"""``orac bench sandbox``: the frames per second each sandbox kind carries, and an eight's time scale there.

In each sandbox kind available here (User-Mode Linux; the KVM guest where it boots; the TCG-emulated QEMU
guest; natively where vcan is), the eight's 41 host-built C nodes (src/orac/protocol/crew.py) run on vcan0, laid out
two ways: one process per node (``orac-node-KIND``) and one process per rower (``orac-node-multi``, at
most one node of each kind per process: the eight's 41 nodes in 8 processes). A
kernel-timed SYNC (the gateway's producer, src/orac/gateway/sync.py) runs at 100 Hz slowed by a time scale, and the
gateway's receive path (src/orac/gateway/canio.py, recvmmsg with the kernel's drop counter) counts every TPDO. A
time scale carries the eight when no TPDO of any SYNC is missing and the kernel dropped nothing; the bench
tries 1, 1.5, 2, 3, 4, 6, 8 and reports the first that carries, the frames per second received there and
the guest's CPU use; when real time carries, it goes on faster (SYNC every 5, 3.3, 2.5 ... 1 ms) to the
most frames per second the kind carries without loss (its capacity). This is the nodes and the receive
path alone: the gateway's processing, Zenoh and shore take their share beside it in a demo. The CPU the
node processes use (/proc/PID/stat) is what a layout costs; at saturation the scheduler's fair share
decides (41 processes get more of a CPU than 8).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from orac import sandbox
from orac.gateway.canio import SocketCanSource
from orac.gateway.sync import SyncProducer
from orac.protocol.crew import crew_for
from orac.protocol.generated import BY_KIND
from orac.repo import ROOT, VENV_BIN
from orac.sandbox import nodes

SCALES = (1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0)
FASTER = (0.5, 1 / 3, 0.25, 0.2, 0.15, 0.1)  # past real time: the most the kind carries (its capacity)
SYNCS = 300  # per try: 3 s of bus time at 100 Hz
LAYOUTS = ("one process per node", "one process per rower")


def _cpu_busy() -> tuple[float, float]:
    """(busy, total) jiffies of every CPU here (/proc/stat)."""
    fields = [float(v) for v in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    idle = fields[3] + (fields[4] if len(fields) > 4 else 0.0)
    return sum(fields) - idle, sum(fields)


def _cpu_s(pids: list[int]) -> float:
    """CPU seconds (user + system) the processes ``pids`` have used (/proc/PID/stat)."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0.0
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += (int(fields[11]) + int(fields[12])) / tick  # utime, stime (fields 14, 15 of stat)
    return total


def _start_nodes(layout: str, boat_type: str, iface: str) -> list[subprocess.Popen[bytes]]:
    crew = crew_for(boat_type).nodes()
    if layout == "one process per rower":
        return [subprocess.Popen(cmd) for cmd in nodes.grouped_commands([(n.kind, n.node_id, None, None)
                                                                         for n in crew], iface)]  # fmt: skip
    return [subprocess.Popen(nodes.command(n.kind, n.node_id, iface)) for n in crew]


def _stop(procs: list[subprocess.Popen[bytes]]) -> None:
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(5.0)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def _operational(source: Any, node_ids: set[int], timeout_s: float) -> set[int]:
    """Node ids whose heartbeat said OPERATIONAL (0x05) within ``timeout_s``."""
    seen: set[int] = set()
    deadline = time.monotonic() + timeout_s
    while seen != node_ids and time.monotonic() < deadline:
        batch = source.recv_batch(0.1)
        if batch is None:
            continue
        for i, cob in enumerate(batch.cob):
            if 0x700 < cob < 0x780 and batch.dlc[i] >= 1 and batch.payload[i][0] == 0x05:
                seen.add(cob - 0x700)
    return seen


def _attempt(label: str, shown: str, bus: Any, source: Any, scale: float, tpdos_per_sync: int, syncs: int,
             pids: list[int]) -> dict[str, Any]:
    """One run at time scale ``scale`` (:func:`_try`), its figures said on stderr."""
    result = _try(bus, source, scale, tpdos_per_sync, syncs, pids)
    print(f"bench sandbox [{label}]: time scale {shown}: "
          f"{result['tpdos_received']}/{result['tpdos_expected']} TPDOs, {result['kernel_drops']} "
          f"kernel drops, {result['frames_per_s']:.0f} frames/s, CPU {100 * result['cpu_busy']:.0f} % "
          f"(nodes {result['nodes_cpu_per_s']:.2f} s/s)",
          file=sys.stderr, flush=True)  # fmt: skip
    return result


def _try(bus: Any, source: Any, scale: float, tpdos_per_sync: int, syncs: int, pids: list[int]) -> dict[str, Any]:
    period = 0.01 * scale
    drops0 = source.kernel_drops
    busy0, total0 = _cpu_busy()
    nodes0, me0 = _cpu_s(pids), sum(os.times()[:2])
    producer = SyncProducer(bus, period)
    t0 = time.monotonic()
    producer.start(count=syncs)
    end = t0 + syncs * period + 0.5  # the last SYNC's TPDOs have half a second
    frames = tpdos = sync_seen = 0
    while time.monotonic() < end:
        batch = source.recv_batch(0.05)
        if batch is None:
            continue
        frames += len(batch)
        for cob in batch.cob:
            if cob == 0x80:
                sync_seen += 1
            elif 0x180 <= cob < 0x580:
                tpdos += 1
    wall = time.monotonic() - t0 - 0.5
    producer.stop()
    busy1, total1 = _cpu_busy()
    nodes_cpu, me_cpu = _cpu_s(pids) - nodes0, sum(os.times()[:2]) - me0
    expected = syncs * tpdos_per_sync
    drops = (source.kernel_drops or 0) - (drops0 or 0)
    return {"time_scale": scale, "syncs": syncs, "syncs_seen": sync_seen, "tpdos_expected": expected,
            "tpdos_received": tpdos, "tpdos_lost": max(0, expected - tpdos), "kernel_drops": drops,
            "frames_per_s": round(frames / wall, 1),
            "cpu_busy": round((busy1 - busy0) / max(total1 - total0, 1.0), 3),
            "nodes_cpu_per_s": round(nodes_cpu / wall, 3), "receiver_cpu_per_s": round(me_cpu / wall, 3),
            "carried": tpdos >= expected and drops == 0 and sync_seen >= syncs}  # fmt: skip


def inner(boat_type: str, layouts: list[str], scales: list[float], syncs: int) -> dict[str, Any]:
    """Inside a sandbox: each layout's tries, from the fastest time scale up to the first that carries."""
    import can  # python-can only in the inner run, on the sandbox's bus

    crew = crew_for(boat_type).nodes()
    tpdos_per_sync = sum(len(BY_KIND[n.kind].tpdos) for n in crew)
    out: dict[str, Any] = {"kind": sandbox.kind_here(), "cpus": os.cpu_count(), "boat_type": boat_type,
                           "nodes": len(crew), "tpdos_per_sync": tpdos_per_sync}  # fmt: skip
    for layout in layouts:
        source = SocketCanSource("vcan0")
        bus = can.Bus(interface="socketcan", channel="vcan0")
        procs = _start_nodes(layout, boat_type, "vcan0")
        tries: list[dict[str, Any]] = []
        try:
            time.sleep(0.5)
            bus.send(can.Message(arbitration_id=0x000, data=[0x01, 0x00], is_extended_id=False))  # NMT start all
            ids = {n.node_id for n in crew}
            up = _operational(source, ids, 15.0)
            if up != ids:
                out[layout] = {"error": f"{len(ids - up)} of {len(ids)} nodes not OPERATIONAL"}
                continue
            label, pids = f"{out['kind']}, {layout}", [p.pid for p in procs]
            for scale in scales:
                tries.append(_attempt(label, f"{scale:g}", bus, source, scale, tpdos_per_sync, syncs, pids))
                if tries[-1]["carried"]:
                    break
            if tries and tries[0]["carried"]:  # real time carried: how much faster still
                for scale in FASTER:
                    tries.append(_attempt(label, f"{scale:.2g}", bus, source, scale, tpdos_per_sync, syncs, pids))
                    if not tries[-1]["carried"]:
                        break
        finally:
            _stop(procs)
            bus.shutdown()
            source.close()
        carried = [t for t in tries if t["carried"]]
        out[layout] = {"tries": tries, "time_scale": carried[0]["time_scale"] if carried else None,
                       "frames_per_s": carried[0]["frames_per_s"] if carried else None,
                       "cpu_busy": carried[0]["cpu_busy"] if carried else None,
                       "nodes_cpu_per_s": carried[0]["nodes_cpu_per_s"] if carried else None,
                       "capacity_frames_per_s": max((t["frames_per_s"] for t in carried), default=None)}  # fmt: skip
    return out


def kinds_here() -> list[tuple[str, str]]:
    """(kind, why) of every sandbox kind that can run here, the one ``orac sandbox`` chooses first."""
    if sandbox.native_vcan():
        return [("native", "vcan0 is native here")]
    found = []
    ok, why = sandbox.kvm_usable()
    if ok:
        found.append(("kvm", why))
    if sandbox.uml_modules_dir() is not None:
        found.append(("uml", "User-Mode Linux"))
    found.append(("tcg", "QEMU without KVM (emulated CPUs)"))
    if not ok:
        found.append(("kvm", f"not usable: {why}"))
    return found


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="orac bench sandbox", description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("--kinds", default="", help="comma-separated kinds to measure (default: every one usable here)")
    p.add_argument("--boat-type", default="8+", help="the crew whose nodes run (default 8+)")
    p.add_argument("--syncs", type=int, default=SYNCS, help=f"SYNCs per try (default {SYNCS})")
    p.add_argument("--layouts", default=",".join(LAYOUTS), help="comma-separated layouts (default both)")
    p.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    layouts = [x for x in args.layouts.split(",") if x]
    if args.inner:
        print(json.dumps(inner(args.boat_type, layouts, list(SCALES), args.syncs)))
        return 0
    wanted = [k for k in args.kinds.split(",") if k]
    results: dict[str, Any] = {}
    for kind, why in kinds_here():
        if (wanted and kind not in wanted) or why.startswith("not usable"):
            if why.startswith("not usable"):
                print(f"  {kind}: {why}")
                results[kind] = {"error": why}
            continue
        cmd = [sys.executable, "-m", "orac.bench.sandbox", "--inner", "--boat-type", args.boat_type,
               "--syncs", str(args.syncs), "--layouts", ",".join(layouts)]  # fmt: skip
        env = dict(os.environ)
        if kind != "native":
            env[sandbox.KIND_VARIABLE] = kind
            cmd = [str(VENV_BIN / "orac"), "sandbox", "--", *cmd]
        t0 = time.monotonic()
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, timeout=1800)
        lines = [line for line in r.stdout.splitlines() if line.startswith("{")]
        if r.returncode != 0 or not lines:
            results[kind] = {"error": (r.stdout + r.stderr)[-600:]}
            print(f"  {kind}: failed: {(r.stdout + r.stderr)[-300:]}")
            continue
        res = json.loads(lines[-1])
        res["wall_s"] = round(time.monotonic() - t0, 1)
        results[kind] = res
        for layout in layouts:
            lay = res.get(layout, {})
            if "error" in lay or lay.get("time_scale") is None:
                print(f"  {kind:<6} {layout:<22}: the eight not carried up to time scale {SCALES[-1]:g} "
                      f"{lay.get('error', '')}")  # fmt: skip
                continue
            print(f"  {kind:<6} ({res['cpus']} CPU) {layout:<22}: the eight ({res['nodes']} nodes) carried at time "
                  f"scale {lay['time_scale']:g}: {lay['frames_per_s']:,.0f} frames/s, guest CPU "
                  f"{100 * lay['cpu_busy']:.0f} %, the nodes' own {lay['nodes_cpu_per_s']:.2f} CPU s/s; most carried "
                  f"(SYNC faster than real time) {lay['capacity_frames_per_s']:,.0f} frames/s")  # fmt: skip
    summary: dict[str, Any] = {}
    for kind, res in results.items():
        for layout in layouts:
            lay = res.get(layout) or {}
            key = f"{kind}_{'per_rower' if layout == 'one process per rower' else 'per_node'}"
            summary[f"{key}_time_scale"] = lay.get("time_scale")
            summary[f"{key}_frames_per_s"] = lay.get("frames_per_s")
            summary[f"{key}_cpu_busy"] = lay.get("cpu_busy")
            summary[f"{key}_nodes_cpu_per_s"] = lay.get("nodes_cpu_per_s")
            summary[f"{key}_capacity_frames_per_s"] = lay.get("capacity_frames_per_s")
    print(json.dumps({"boat_type": args.boat_type, **summary, "results": results}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
