"""``orac bench link``: the gateway's cost and the shore link's latency, with baselines.

- Gateway CPU per second of stream: a synthetic raw log of a single scull (8 nodes) and
  of an eight (41 nodes), at 100 Hz with every node's TPDOs, fed as fast as possible
  through the gateway's real pipeline and recorder (and publisher, with nobody
  listening); the real-time factor is simulated seconds per CPU second on one core,
  the eight beside the single as baseline.
- Recording size per hour, single and eight, from the same runs (raw candump log +
  SQLite samples), against Peach's "4 h of an eight" as the storage yardstick.
- SYNC → shore latency: one ``orac demo`` session (on vcan0, in User-Mode Linux where
  needed); shore measures each live sample's arrival against the kernel time of its
  SYNC; baseline is the 10 ms sample period.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import can
import zenoh

from gateway.assembler import ExpectedNode
from gateway.pipeline import Pipeline
from gateway.publisher import BoatLink, session_config
from gateway.recorder import Recorder
from protocol.generated import BY_KIND

ROOT = Path(__file__).resolve().parent.parent
SINGLE = [("boat", 1, 0x10), ("seat", 1, 0x20), ("oarlock", 1, 0x30), ("oarlock", 2, 0x31), ("oarangle", 1, 0x40),
          ("oarangle", 2, 0x41), ("stretcher", 1, 0x50), ("hr", 1, 0x60)]
EIGHT = ([("boat", 1, 0x10)] + [("seat", s, 0x20 + s - 1) for s in range(1, 9)]
         + [("oarlock", o, 0x30 + o - 1) for o in range(1, 9)] + [("oarangle", o, 0x40 + o - 1) for o in range(1, 9)]
         + [("stretcher", s, 0x50 + s - 1) for s in range(1, 9)] + [("hr", s, 0x60 + s - 1) for s in range(1, 9)])


def synthetic_frames(crew: list[tuple[str, int, int]], seconds: float, rate_hz: float = 100.0) -> list[can.Message]:
    """SYNC plus every node's TPDOs per sample, with heartbeats at 100 ms: what the bus carries."""
    frames: list[can.Message] = []
    t = 1.7e9
    for k in range(round(seconds * rate_hz)):
        counter = k % 240 + 1
        t_k = t + k / rate_hz
        frames.append(can.Message(timestamp=t_k, arbitration_id=0x80, data=[counter], is_extended_id=False))
        for j, (kind, _inst, node_id) in enumerate(crew):
            for pdo in BY_KIND[kind].tpdos:
                data = bytearray(pdo.length)
                data[0] = counter
                frames.append(can.Message(timestamp=t_k + 1e-4 * (j + 1), arbitration_id=pdo.cob_id(node_id),
                                          data=bytes(data), is_extended_id=False))
            if k % 10 == 0:
                frames.append(can.Message(timestamp=t_k + 5e-3, arbitration_id=0x700 + node_id, data=[0x05],
                                          is_extended_id=False))
    return frames


def gateway_cost(crew: list[tuple[str, int, int]], seconds: float, z: zenoh.Session) -> dict[str, float]:
    expected = [ExpectedNode(f"{k}{i}", nid, BY_KIND[k]) for k, i, nid in crew]
    frames = synthetic_frames(crew, seconds)
    with tempfile.TemporaryDirectory(prefix="orac-bench-") as tmp:
        directory = Path(tmp) / "session"
        names = [e.name for e in expected]
        link = BoatLink(z, "bench", names)
        recorder = Recorder(directory, "bench", names)
        pipeline = Pipeline(expected)
        cpu0 = time.process_time()
        for msg in frames:
            recorder.frame(msg)
            for rec in pipeline.feed(msg):
                link.samples(recorder.record(rec))
            recorder.maybe_sync()
        for rec in pipeline.finish():
            link.samples(recorder.record(rec))
        recorder.close()
        cpu = time.process_time() - cpu0
        link.close()
        size = sum(f.stat().st_size for f in directory.iterdir())
    return {"nodes": len(crew), "frames": len(frames), "cpu_s": cpu, "real_time_factor": seconds / cpu,
            "cpu_ms_per_stream_s": 1e3 * cpu / seconds, "recording_mb_per_hour": size / seconds * 3600 / 1e6,
            "records": pipeline.counters.records_complete}


def latency(seconds: float) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix="orac-bench-demo-") as tmp:
        r = subprocess.run([str(ROOT / ".venv" / "bin" / "orac"), "demo", "--seconds", str(seconds), "--json",
                            "--out", tmp], capture_output=True, text=True, timeout=900)
        if r.returncode != 0:
            return {"error": r.stderr[-500:]}
        summary = json.loads((Path(tmp) / "shore" / "shore-summary.json").read_text())
        demo = json.loads(r.stdout.strip().splitlines()[-1])
        return {**summary.get("latency_ms", {}), "time_scale_note": "demo in UML runs time-scaled; latency is "
                                                                    "per sample, unaffected",
                "samples_lost": demo.get("samples_lost")}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac bench link", description=__doc__.splitlines()[0] if __doc__ else "")
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per cost run")
    parser.add_argument("--no-latency", action="store_true", help="skip the vcan demo (latency)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    results: dict[str, Any] = {}
    with zenoh.open(session_config([])) as z:
        single = gateway_cost(SINGLE, args.seconds, z)
        eight = gateway_cost(EIGHT, args.seconds, z)
    results["single"], results["eight"] = single, eight
    print("gateway pipeline + recorder + publisher, as fast as possible on one core:")
    for name, r in (("single scull", single), ("eight", eight)):
        print(f"  {name:<13} {r['nodes']:>2} nodes, {r['frames'] / args.seconds:>6.0f} frames/s: "
              f"{r['cpu_ms_per_stream_s']:7.1f} ms CPU per second of stream = {r['real_time_factor']:6.1f}x real time;"
              f" recording {r['recording_mb_per_hour']:7.1f} MB/h")
    print(f"  eight vs single: {eight['cpu_ms_per_stream_s'] / single['cpu_ms_per_stream_s']:.2f}x the CPU for "
          f"{eight['nodes'] / single['nodes']:.1f}x the nodes")
    from gateway import recorder as recorder_module

    compact = recorder_module.PAYLOAD_FORMAT
    recorder_module.PAYLOAD_FORMAT = 1  # the baseline beside it: the whole payload as JSON per row
    with zenoh.open(session_config([])) as z:
        eight_v1 = gateway_cost(EIGHT, args.seconds, z)
    recorder_module.PAYLOAD_FORMAT = compact
    results["eight_payload_format_1"] = eight_v1
    print(f"  recording of the eight: {eight['recording_mb_per_hour']:.0f} MB/h (sample format {compact}) vs "
          f"{eight_v1['recording_mb_per_hour']:.0f} MB/h (format 1, whole JSON payloads) "
          f"(x{eight['recording_mb_per_hour'] / eight_v1['recording_mb_per_hour']:.2f})")
    hours_per_32gb = 32e3 / eight["recording_mb_per_hour"]
    print(f"  storage: an eight at full rate fills 32 GB in {hours_per_32gb:.0f} h (Peach: 4 h of an eight)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"  peak memory of this process: {peak:.0f} MB")
    if not args.no_latency and os.environ.get("ORAC_BENCH_NO_VCAN") is None:
        results["latency_ms"] = latency(10.0)
        lat = results["latency_ms"]
        if "median" in lat:
            print(f"SYNC -> sample at shore (loopback, single scull): median {lat['median']:.1f} ms, "
                  f"p99 {lat['p99']:.1f} ms, max {lat['max']:.1f} ms over {lat['samples']} samples "
                  f"(sample period 10 ms: x{lat['median'] / 10:.2f} median)")
        else:
            print(f"latency: the demo did not run: {lat.get('error')}", file=sys.stderr)
    if args.json:
        print(json.dumps(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
