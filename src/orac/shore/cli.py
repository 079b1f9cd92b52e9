"""``orac shore``: subscribe to a boat and store what arrives."""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path

import zenoh

from orac.protocol.security import Squad, SquadError, apply_client_security
from orac.protocol.zenoh_link import peer_config
from orac.shore.catalog import seal
from orac.shore.store import StoreError, read_catalog
from orac.shore.subscriber import ShoreSubscriber


def parse_crew(items: list[str]) -> dict[int, str]:
    """``["1=anna", "2=emma"]`` -> {1: "anna", 2: "emma"}."""
    out: dict[int, str] = {}
    for item in items:
        seat, sep, rower = item.partition("=")
        if not sep or not seat.strip().isdigit() or not rower.strip():
            raise ValueError(f"--crew {item!r}: give SEAT=ROWER, e.g. 1=anna")
        out[int(seat)] = rower.strip()
    return out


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
    parser.add_argument("--crew", action="append", default=[], metavar="SEAT=ROWER",
                        help="who sits where (seat numbered from the bow); repeatable; the start event's crew wins")
    parser.add_argument("--db", default=None, metavar="postgresql://...",
                        help="also publish the sealed session (catalog and strokes) to this PostgreSQL database")
    parser.add_argument("--no-seal", action="store_true",
                        help="keep the session in the live store (do not seal it into Parquet when complete)")
    args = parser.parse_args(argv)
    try:
        crew = parse_crew(args.crew)
    except ValueError as exc:
        print(f"orac shore: {exc}", file=sys.stderr)
        return 2
    connect = args.connect or ["tcp/127.0.0.1:7447"]
    conf = peer_config(listen=args.listen, connect=connect)
    if args.squad is not None:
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
    sealed = None
    if summary.settled and summary.session and not args.no_seal:
        try:
            sealed = seal(args.out, summary.session, crew=crew, boat=args.boat)
            if not summary.complete:
                absent = max(summary.absent_at_boat.values(), default=0)
                print(f"orac shore: sealed session {summary.session} without the {absent} SYNCs its boat's record "
                      f"lacks too (they are absent from the catalog's counts, not lost here)", file=sys.stderr)
            if args.db:
                from orac.shore.pgstore import PgStore  # psycopg, only with --db

                pg = PgStore(args.db)
                try:
                    pg.publish_session(sealed, read_catalog(args.out, summary.session))
                finally:
                    pg.close()
        except StoreError as exc:
            print(f"orac shore: {exc}", file=sys.stderr)
            return 1
        except KeyboardInterrupt:  # stopped while sealing: the live store holds everything; say so, seal later
            print(f"orac shore: stopped while sealing; the session stays in the live store (orac store seal "
                  f"{args.out} {summary.session})", file=sys.stderr)
    if args.json:
        print(json.dumps({"received": summary.received, "live": summary.live, "fetched": summary.fetched,
                          "missing": missing, "absent_at_boat": sum(summary.absent_at_boat.values()),
                          "ended": summary.ended, "samples_expected": summary.samples_expected,
                          "history_queries": summary.history_queries, "caught_up_s": summary.caught_up_s,
                          "sealed": str(sealed) if sealed else None}))
    else:
        print(f"shore: {sum(summary.received.values())} samples stored in {args.out}, {missing} missing, "
              f"session {'ended' if summary.ended else 'did not end'}")
    return 0 if summary.complete else 1
