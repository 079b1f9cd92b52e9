"""A crew's full stream through the real boat link, for the radio fault test and the link benchmark.

Publishes an eight's worth of node samples (one per node per SYNC, at the
sample rate, recorded to the boat's SQLite record first exactly as the
gateway does) through a :class:`orac.sandbox.radio.RadioLink` to a shore
subscriber, optionally cutting the link for a while, and reports what
shore ended with. No CAN is involved: this exercises the radio path alone.
"""

from __future__ import annotations

import argparse
import json
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import zenoh

from orac.gateway.assembler import NodeSample, Record
from orac.gateway.publisher import BoatLink, recorded_history, session_config
from orac.gateway.recorder import Recorder
from orac.protocol.crew import crew_for
from orac.sandbox.radio import RadioLink

EIGHT_NODES = [n.name for n in crew_for("8+").nodes()]  # the crew model's (src/orac/protocol/crew.py)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def run(out: Path, seconds: float, cut_at_s: float | None, outage_s: float, rate_hz: float = 100.0,
        nodes: list[str] | None = None, shore_timeout_s: float = 120.0) -> dict[str, Any]:
    nodes = list(nodes or EIGHT_NODES)
    boat = "crew8"
    port = _free_port()
    radio = RadioLink(port)
    sessions = out / "boat"
    session = "session-1"
    shore_dir = out / "shore"
    n = round(seconds * rate_hz)
    with zenoh.open(session_config([f"tcp/127.0.0.1:{port}"])) as z:
        link = BoatLink(z, boat, nodes, recorded_history(sessions))
        shore = subprocess.Popen([sys.executable, "-m", "orac.cli", "shore", "--boat", boat, "--connect",
                                  radio.endpoint, "--out", str(shore_dir), "--timeout", str(shore_timeout_s),
                                  "--json"], stdout=subprocess.PIPE)
        try:
            if not link.wait_for_subscribers(20):
                raise RuntimeError("shore did not subscribe within 20 s")
            recorder = Recorder(sessions / session, session, nodes)
            link.event("start", session=session, nodes=nodes, samples_expected=n, sample_rate_hz=rate_hz,
                       schema=recorder.schema.as_dict())
            t0 = time.monotonic()
            cut_done = restored = False
            cut_time = restore_time = None
            for seq in range(1, n + 1):
                due = t0 + (seq - 1) / rate_hz
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                rec = Record(seq, ((seq - 1) % 240) + 1, time.time())
                for i, name in enumerate(nodes):
                    rec.samples[name] = NodeSample(name, {"sync_counter": rec.sync_counter, "status": 0,
                                                          "value": (seq * 31 + i) % 1000 / 10.0})
                link.publish(recorder.record(rec))
                recorder.maybe_sync()
                elapsed = time.monotonic() - t0
                if cut_at_s is not None and not cut_done and elapsed >= cut_at_s:
                    radio.cut()
                    cut_done, cut_time = True, time.monotonic()
                    print(f"crewstream: radio cut at sample {seq}", file=sys.stderr, flush=True)
                if cut_done and not restored and elapsed >= (cut_at_s or 0) + outage_s:
                    radio.restore()
                    restored, restore_time = True, time.monotonic()
                    print(f"crewstream: radio back at sample {seq}", file=sys.stderr, flush=True)
                radio.check()
            late_s = time.monotonic() - t0 - seconds
            recorder.write_summary({"samples": n})
            recorder.close()
            if cut_done and not restored:
                radio.restore()
                restore_time = time.monotonic()
            link.event("end", session=session, samples_expected=n, syncs_seen=n)
            end_time = time.monotonic()
            shore_out, _ = shore.communicate(timeout=shore_timeout_s + 60)
            done_time = time.monotonic()
            result = json.loads(shore_out.decode().strip().splitlines()[-1])
            status = link.link_state()
        finally:
            if shore.poll() is None:
                shore.kill()
            link.close()
            radio.close()
    summary = json.loads((shore_dir / "shore-summary.json").read_text())
    return {
        "nodes": len(nodes), "samples_per_node": n, "samples_total": n * len(nodes),
        "shore_received_total": sum(result["received"].values()),
        "shore_missing": result["missing"], "shore_live_total": sum(result["live"].values()),
        "shore_fetched_total": sum(result["fetched"].values()), "history_queries": result["history_queries"],
        "outage_s": outage_s if cut_at_s is not None else 0.0,
        "catch_up_after_restore_s": round(done_time - restore_time, 2) if restore_time else None,
        "catch_up_after_end_s": round(done_time - end_time, 2),
        "publisher_late_s": round(late_s, 2), "boat_backlog_view": status["backlog_samples"],
        "shore_summary": summary, "radio_cuts": radio.cuts,
        "cut_time": cut_time is not None,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orac.bench.crewstream", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seconds", type=float, default=90.0)
    parser.add_argument("--cut-at", type=float, default=10.0)
    parser.add_argument("--outage", type=float, default=60.0)
    parser.add_argument("--nodes", type=int, default=len(EIGHT_NODES))
    args = parser.parse_args(argv)
    result = run(args.out, args.seconds, args.cut_at if args.outage > 0 else None, args.outage,
                 nodes=EIGHT_NODES[: args.nodes])
    print(json.dumps(result))
    return 0 if result["shore_missing"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
