"""``orac shore``: subscribe to a boat and store what arrives."""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path

import zenoh

from protocol.zenoh_link import peer_config
from shore.subscriber import ShoreSubscriber


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac shore", description="receive and store a boat's stream")
    parser.add_argument("--boat", required=True, help="boat id (its Zenoh key segment)")
    parser.add_argument("--connect", action="append", default=None,
                        help="Zenoh endpoint of the boat (default tcp/127.0.0.1:7447); repeatable")
    parser.add_argument("--listen", action="append", default=[], help="Zenoh endpoint to listen on; repeatable")
    parser.add_argument("--out", type=Path, required=True, help="directory to store samples in")
    parser.add_argument("--timeout", type=float, default=30.0, help="give up after this many seconds of silence")
    parser.add_argument("--ready-file", type=Path, default=None, help="touch this file once subscribed")
    parser.add_argument("--id", default="shore", help="this shore station's name (its ack key segment)")
    parser.add_argument("--squad", type=Path, default=None,
                        help="squad directory (orac squad init): connect with TLS and the identity --id")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = parser.parse_args(argv)
    connect = args.connect or ["tcp/127.0.0.1:7447"]
    conf = peer_config(listen=args.listen, connect=connect)
    if args.squad is not None:
        from protocol.security import Squad, SquadError, apply_client_security

        try:
            conf = apply_client_security(conf, Squad.load(args.squad), args.id)
        except SquadError as exc:
            print(f"orac shore: {exc}", file=sys.stderr)
            return 2

    def stop(_signum: int, _frame: object) -> None:  # SIGTERM ends like Ctrl-C: summary written, lacks reported
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    with zenoh.open(conf) as z:
        sub = ShoreSubscriber(z, args.boat, args.out, shore_id=args.id)
        if args.ready_file:
            args.ready_file.touch()
        summary = sub.run(args.timeout)
    missing = sum(len(v) for v in summary.missing.values())
    if args.json:
        print(json.dumps({"received": summary.received, "live": summary.live, "fetched": summary.fetched,
                          "missing": missing, "absent_at_boat": sum(summary.absent_at_boat.values()),
                          "ended": summary.ended, "samples_expected": summary.samples_expected,
                          "history_queries": summary.history_queries, "caught_up_s": summary.caught_up_s}))
    else:
        print(f"shore: {sum(summary.received.values())} samples stored in {args.out}, {missing} missing, "
              f"session {'ended' if summary.ended else 'did not end'}")
    return 0 if summary.complete else 1
