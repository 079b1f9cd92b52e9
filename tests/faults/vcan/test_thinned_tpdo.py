"""A secondary TPDO on every Nth SYNC only (boat configuration ``[tpdo_every]``): the gateway sets the node up
over SDO (0x1019 = 240, 0x1801:2 = N, :6 = 1), the node sends it on counters 1, 1 + N, ..., and every record
is still complete: the thinned fields are where they belong, nothing is marked missing."""

from __future__ import annotations

from pathlib import Path

from orac.gateway.recorder import SessionReader, raw_frames

from .harness import finish, needs_vcan, simulate, start_gateway, start_node, stop, write_config

pytestmark = needs_vcan
EVERY = 10


def test_seat_encoder_counts_every_tenth_sync(tmp_path: Path) -> None:
    sim_dir = simulate(tmp_path, 6)
    node = start_node(sim_dir)
    config = write_config(tmp_path)
    config.write_text(config.read_text() + f"[tpdo_every]\nseat = {{ 2 = {EVERY} }}\n")
    gw = start_gateway(config, "thinned", seconds=5)
    try:
        summary, _err = finish(gw)
    finally:
        stop(node)
        stop(gw)
    assert summary["records_incomplete"] == 0 and summary["syncs_seen"] == 500, summary
    reader = SessionReader(Path(summary["recording"]))
    rows = list(reader.samples("seat1"))
    reader.close()
    assert len(rows) == 500 and all(r["valid"] and not r["missing"] for r in rows)
    with_counts = [r["sync_counter"] for r in rows if "encoder_counts" in r["values"]]
    assert with_counts == [c for c in (r["sync_counter"] for r in rows) if (c - 1) % EVERY == 0]
    assert len(with_counts) == 500 // EVERY
    assert all("velocity" in r["values"] for r in rows)  # TPDO 1 still every SYNC
    ids = [m.arbitration_id for m in raw_frames(Path(summary["recording"]))]
    assert ids.count(0x2A0) == 500 // EVERY and ids.count(0x1A0) == 500
