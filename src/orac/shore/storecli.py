"""``orac store``: the shore store from the command line.

``orac store import SRC --out DIR --boat ID``   copy a JSON-lines shore directory (the old store) into DIR
``orac store seal DIR [--session S] [--crew 1=anna ...]``   seal a live session into Parquet (and strokes, catalog)
``orac store sessions ROOT``                    the sealed sessions under a store root (one boat or many)
``orac store query ROOT NAME [KEY=VALUE ...] [--db DSN]``   one of src/orac/shore/query.py's questions, as JSON lines
``orac store publish ROOT --db DSN``            put every sealed session's catalog and strokes in PostgreSQL
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from orac.shore import catalog, store
from orac.shore.cli import parse_crew
from orac.shore.query import QUERIES, DuckStore, Store


def _value(text: str) -> Any:
    try:
        return int(text)
    except ValueError:
        return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orac store", description="the shore store")
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("import", help="copy a JSON-lines shore directory into a store")
    p.add_argument("source", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--boat", required=True, help="the boat's id")
    p = sub.add_parser("seal", help="seal a live session into Parquet")
    p.add_argument("directory", type=Path)
    p.add_argument("--session", default=None, help="default: the newest live session")
    p.add_argument("--crew", action="append", default=[], metavar="SEAT=ROWER")
    p = sub.add_parser("sessions", help="list sealed sessions")
    p.add_argument("root", type=Path)
    p = sub.add_parser("query", help="ask one of the store's questions")
    p.add_argument("root", type=Path)
    p.add_argument("name", choices=sorted(QUERIES))
    p.add_argument("params", nargs="*", metavar="KEY=VALUE")
    p.add_argument("--db", default=None, help="ask PostgreSQL instead of the embedded store")
    p = sub.add_parser("publish", help="publish sealed sessions to PostgreSQL")
    p.add_argument("root", type=Path)
    p.add_argument("--db", required=True)
    args = parser.parse_args(argv)
    try:
        if args.cmd == "import":
            n = store.import_jsonl(args.source, args.out, args.boat)
            print(f"orac store: {n} samples imported into {args.out}")
        elif args.cmd == "seal":
            out = catalog.seal(args.directory, args.session, crew=parse_crew(args.crew))
            print(f"orac store: sealed {out}")
        elif args.cmd == "sessions":
            for row in DuckStore(args.root).query("sessions"):
                print(json.dumps(row, default=str))
        elif args.cmd == "query":
            params = {}
            for item in args.params:
                k, sep, v = item.partition("=")
                if not sep:
                    raise ValueError(f"{item!r}: give KEY=VALUE")
                params[k] = _value(v)
            target: Store
            if args.db:
                from orac.shore.pgstore import PgStore  # psycopg, only for PostgreSQL

                target = PgStore(args.db)
            else:
                target = DuckStore(args.root)
            for row in target.query(args.name, **params):
                print(json.dumps(row, default=str))
        elif args.cmd == "publish":
            from orac.shore.pgstore import PgStore  # psycopg, only for PostgreSQL

            pg = PgStore(args.db)
            try:
                for key, n in pg.publish(args.root).items():
                    print(f"orac store: {key}: {n} strokes published")
            finally:
                pg.close()
    except (store.StoreError, ValueError, FileNotFoundError) as exc:
        print(f"orac store: {exc}", file=sys.stderr)
        return 2
    return 0
