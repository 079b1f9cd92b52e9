"""One simulated session through the C seat, boat and heart-rate nodes on vcan0 and the gateway.

Run where vcan0 exists (``orac sandbox -- python -m tests.motion.bus_session OUT [options]``):
simulates the session, starts the nodes on their stimulus, runs the gateway
(configuration over SDO, SYNC, alignment, recording, the ``motion`` stream),
then writes every recorded stream as ``OUT/samples/<stream>.jsonl`` (the same
rows shore stores) and ``OUT/result.json`` (the instruments' figures against
truth). Only the motion instruments run, so the bus and the one CPU of the
sandbox carry just what this issue is about.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

from orac.gateway.config import parse
from orac.gateway.recorder import SessionReader
from orac.gateway.session import Gateway
from orac.instruments import boat, hr, seat
from orac.sandbox import nodes
from orac.sim import scenario
from orac.sim.output import read_manifest, read_setup

INSTRUMENTS = {m.KIND: m for m in (seat, boat, hr)}


def _slip_seat_wheel(path: Path, row: int, counts: int) -> None:
    """Add ``counts`` to the seat encoder from stimulus record ``row`` on (a slipping wheel)."""
    lines = path.read_text().splitlines()
    data = [i for i, line in enumerate(lines) if line and not line.startswith("#")]
    header, records = data[0], data[1:]
    column = lines[header].split(",").index("encoder_counts")
    for i in records[row:]:
        fields = lines[i].split(",")
        fields[column] = str(int(fields[column]) + counts)
        lines[i] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")


def run(out: Path, seconds: float, rate: float, seed: int, current_m_s: float, encoder_scale_m: float,
        motion: dict[str, Any] | None = None, seat_jump: tuple[int, int] | None = None) -> dict[str, Any]:
    sim_dir = out / "sim"
    scenario.generate(sim_dir, seconds=seconds, rate_spm=rate, seed=seed, encoder_scale_m=encoder_scale_m,
                      current_m_s=current_m_s)
    if seat_jump is not None:
        _slip_seat_wheel(sim_dir / "stimulus" / "seat-1.csv", *seat_jump)
    manifest = read_manifest(sim_dir)
    run_nodes = [n for n in manifest.nodes if n.kind in INSTRUMENTS]
    raw: dict[str, Any] = {
        "boat": "motion-test", "sample_rate_hz": manifest.sample_rate_hz, "recording_dir": str(out / "gateway"),
        "zenoh": {"listen": ["tcp/127.0.0.1:0"]},
        "nodes": [{"kind": n.kind, "instance": n.instance, "node_id": n.node_id,
                   "parameters": INSTRUMENTS[n.kind].node_parameters(sim_dir, read_setup(sim_dir), n.instance)}
                  for n in run_nodes],
    }
    config = parse(raw)
    if motion:
        object.__setattr__(config, "motion", motion)
    procs = []
    try:
        for n in run_nodes:
            cmd = nodes.command(n.kind, n.node_id, stimulus=sim_dir / n.stimulus, nv=out / f"nv-{n.kind}.bin")
            procs.append(subprocess.Popen(cmd))
        gateway = Gateway(config)
        summary = gateway.run(manifest.n_samples, out / "gateway" / "session-1")
    finally:
        for p in procs:
            p.terminate()
            p.wait(timeout=5)
    reader = SessionReader(out / "gateway" / "session-1")
    samples = out / "samples"
    samples.mkdir(parents=True, exist_ok=True)
    for name in gateway.stream_names():
        with (samples / f"{name}.jsonl").open("w") as f:
            for row in reader.samples(name):
                f.write(json.dumps(row) + "\n")
    reader.close()
    result: dict[str, Any] = {"samples_expected": manifest.n_samples, "records_complete": summary.records_complete,
                              "sync_gaps": summary.sync_gaps}
    for kind in sorted({n.kind for n in run_nodes}):
        result.update(INSTRUMENTS[kind].evaluate(samples, sim_dir, manifest))
    (out / "result.json").write_text(json.dumps(result, indent=2, sort_keys=True) + "\n")
    return result


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", type=Path)
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--rate", type=float, default=34.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--current", type=float, default=0.0)
    p.add_argument("--encoder-scale", type=float, default=1e-4)
    p.add_argument("--seat-jump", type=int, nargs=2, metavar=("SAMPLE", "COUNTS"),
                   help="the seat wheel slips COUNTS counts at stimulus record SAMPLE")
    args = p.parse_args(argv)
    result = run(args.out, args.seconds, args.rate, args.seed, args.current, args.encoder_scale,
                 seat_jump=tuple(args.seat_jump) if args.seat_jump else None)
    print(json.dumps(result, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
