"""``orac gateway``: run the boat gateway from a boat configuration file."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import zenoh

from gateway.config import ConfigError, load
from gateway.publisher import SamplePublisher, session_config
from gateway.session import Gateway, GatewayError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac gateway", description="CANopen master, recorder and Zenoh publisher")
    parser.add_argument("--config", "-c", required=True, type=Path, help="boat configuration (TOML)")
    parser.add_argument("--check", action="store_true", help="validate the configuration and exit (no bus needed)")
    parser.add_argument("--seconds", type=float, default=60.0, help="session length (default 60)")
    parser.add_argument("--out", type=Path, default=None, help="session directory (default under recording_dir)")
    parser.add_argument("--wait-shore", type=float, default=10.0,
                        help="seconds to wait for a shore subscriber before recording standalone (default 10)")
    parser.add_argument("--json", action="store_true", help="print the session summary as JSON")
    args = parser.parse_args(argv)
    try:
        config = load(args.config)
    except ConfigError as exc:
        print(f"orac gateway: {exc}", file=sys.stderr)
        return 2
    if args.check:
        print(f"{args.config}: OK, boat {config.boat}, {len(config.nodes)} node(s), {config.sample_rate_hz:g} Hz")
        return 0
    samples = round(args.seconds * config.sample_rate_hz)
    out = args.out or config.recording_dir / time.strftime("session-%Y%m%d-%H%M%S")
    with zenoh.open(session_config(config.zenoh_listen, config.zenoh_connect)) as z:
        publisher = SamplePublisher(z, config.boat, [n.name for n in config.nodes])
        if args.wait_shore > 0 and not publisher.wait_for_subscribers(args.wait_shore):
            print("gateway: no shore subscriber; recording standalone", file=sys.stderr)
        try:
            summary = Gateway(config, publisher).run(samples, out)
        except GatewayError as exc:
            print(f"orac gateway: {exc}", file=sys.stderr)
            return 1
        finally:
            time.sleep(0.2)  # let the last puts leave before the session closes
            publisher.close()
    if args.json:
        print(json.dumps(vars(summary), sort_keys=True))
    else:
        print(f"recorded {summary.records_complete}/{summary.samples_expected} complete records in {summary.recording}")
    return 0
