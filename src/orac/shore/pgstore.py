"""The shared store: the catalog and per-stroke metrics of many boats in one PostgreSQL database.

A squad's or a federation's shore stations each keep their embedded store (src/orac/shore/store.py) and publish every
sealed session here (``orac shore --db postgresql://...`` does it when a session is sealed; ``orac store
publish`` does it for a whole store). The tables and columns are src/orac/shore/catalog.py's TABLES, the questions
src/orac/shore/query.py's QUERIES, run unchanged. Publishing a session again replaces its rows (one transaction), so
it is safe to repeat. Samples stay in the stations' Parquet: PostgreSQL holds what is queried across boats.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import psycopg
import pyarrow.parquet as pq

from orac.shore import catalog, store
from orac.shore.query import QUERIES, catalog_records, catalog_rows

_KEYS = {"boats": ("boat",), "rowers": ("rower",)}


def schema_sql() -> list[str]:
    out = []
    for table, cols in catalog.TABLES.items():
        body = ", ".join(f"{n} {t}" for n, t in cols)
        key = _KEYS.get(table)
        if key:
            body += f", PRIMARY KEY ({', '.join(key)})"
        out.append(f"CREATE TABLE IF NOT EXISTS {table} ({body})")
    out.append("CREATE INDEX IF NOT EXISTS strokes_rower ON strokes (rower)")
    out.append("CREATE INDEX IF NOT EXISTS strokes_session ON strokes (boat, session)")
    return out


class PgStore:
    def __init__(self, dsn: str) -> None:
        try:
            self.con = psycopg.connect(dsn, autocommit=False)
        except psycopg.Error as exc:
            raise store.StoreError(f"cannot connect to {dsn}: {exc}") from None
        with self.con.transaction():
            for stmt in schema_sql():
                self.con.execute(stmt)

    def close(self) -> None:
        self.con.close()

    def publish_session(self, session_directory: Path, record: dict[str, Any]) -> int:
        """Put one sealed session (its catalog record and strokes) in; return the strokes written."""
        rows = catalog_rows([record])
        boat, session = record["session"]["boat"], record["session"]["session"]
        strokes_path = session_directory / store.STROKES_FILE
        strokes = pq.read_table(strokes_path).to_pylist() if strokes_path.exists() else []
        with self.con.transaction():
            for table in ("sessions", "crews", "calibrations", "strokes"):
                self.con.execute(f"DELETE FROM {table} WHERE boat = %s AND session = %s", (boat, session))
            for b in rows["boats"]:
                self.con.execute("INSERT INTO boats VALUES (%s, %s) ON CONFLICT (boat) DO UPDATE "
                                 "SET seats = GREATEST(boats.seats, EXCLUDED.seats)", (b["boat"], b["seats"]))
            for r in rows["rowers"]:
                self.con.execute("INSERT INTO rowers VALUES (%s, %s) ON CONFLICT (rower) DO NOTHING",
                                 (r["rower"], r["name"]))
            for table in ("sessions", "crews", "calibrations", "strokes"):
                names = [n for n, _t in catalog.TABLES[table]]
                data = rows[table] if table != "strokes" else strokes
                if not data:
                    continue
                marks = ", ".join(["%s"] * len(names))
                with self.con.cursor() as cur:
                    cur.executemany(f"INSERT INTO {table} ({', '.join(names)}) VALUES ({marks})",
                                    [tuple(r.get(n) for n in names) for r in data])
        return len(strokes)

    def publish(self, root: Path) -> dict[str, int]:
        """Every sealed session under a store root; (boat/session -> strokes written)."""
        out = {}
        for d, rec in catalog_records(root):
            out[f"{rec['session']['boat']}/{rec['session']['session']}"] = self.publish_session(d, rec)
        return out

    def query(self, name: str, **params: Any) -> list[dict[str, Any]]:
        text = QUERIES[name]
        with self.con.cursor() as cur:
            cur.execute(text, {k: v for k, v in params.items() if f"%({k})s" in text})
            names = [d.name for d in cur.description or []]
            rows = [dict(zip(names, r, strict=True)) for r in cur.fetchall()]
        self.con.rollback()
        return rows
