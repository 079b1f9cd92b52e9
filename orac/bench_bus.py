"""CAN bus load of whole crews at 100 Hz from the protocol tables, and the demo's recorded bus beside it.

The calculation (protocol/busload.py) counts every frame a crew's nodes and the gateway put on the bus:
SYNC, TIME, each node's TPDOs and heartbeat; nominal (no stuff bits) and with worst-case bit stuffing.
DESIGN §10 asks for an eight within 60 % of a 1 Mbit/s bus. Given a recorded session (``--record``,
a gateway's recorded session), the frames counted there are printed beside the calculation for that boat.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from protocol.busload import THINNED_FOR_LARGE_CREWS, bus_load, crew_kinds

CREWS = ("1x", "2x", "4-", "4x", "8+")
GOAL_PCT = 60.0


def recorded_frames(raw_log: Path) -> dict[str, int]:
    """Frames in a candump -L log (a file, or a session directory's segments), counted per CAN identifier
    class (sync, time, heartbeat, emcy, tpdo, ...)."""
    from gateway.recorder import raw_frames, read_log

    classes: Counter[str] = Counter()
    for msg in raw_frames(raw_log) if raw_log.is_dir() else read_log(raw_log):
        can_id = msg.arbitration_id
        cls = {0x080: "sync", 0x100: "time"}.get(can_id) or (
            "heartbeat" if 0x700 <= can_id < 0x780 else "emcy" if 0x081 <= can_id < 0x100 else
            "tpdo" if 0x180 <= can_id < 0x580 else "sdo/other")  # fmt: skip
        classes[cls] += 1
    return dict(classes)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="orac bench bus", description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("--rate", type=float, default=100.0, help="sample (SYNC) rate, Hz (default 100)")
    p.add_argument("--heartbeat-ms", type=float, default=100.0, help="heartbeat period (default 100, the gateway's)")
    p.add_argument("--record", type=Path, default=None,
                   help="a recorded session (directory or candump log) of a single")
    args = p.parse_args(argv)
    out: dict[str, object] = {}
    print(f"bus load at {args.rate:g} Hz, heartbeats every {args.heartbeat_ms:g} ms, 1 Mbit/s "
          f"(DESIGN goal for an eight: within {GOAL_PCT:g} %)")  # fmt: skip
    for name in CREWS:
        kinds = crew_kinds(name)
        load = bus_load(kinds, args.rate, args.heartbeat_ms)
        print(f"  {name:<3} {len(kinds):>3} nodes: {load.describe()}")
        out[name] = {"nodes": len(kinds), "frames_per_s": round(load.frames_per_s, 1),
                     "nominal_pct": round(load.nominal_pct, 2), "worst_pct": round(load.worst_pct, 2)}  # fmt: skip
    thin = ", ".join(f"{k} TPDO {n} every {e}" for k, m in THINNED_FOR_LARGE_CREWS.items() for n, e in m.items())
    print(f"  with [tpdo_every] for large crews ({thin}) and heartbeats every 1000 ms:")
    for name in CREWS[2:]:
        kinds = crew_kinds(name)
        thinned = bus_load(kinds, args.rate, 1000.0, every=THINNED_FOR_LARGE_CREWS)
        base = bus_load(kinds, args.rate, args.heartbeat_ms)
        print(f"  {name:<3} {len(kinds):>3} nodes: {thinned.describe()} (x{thinned.nominal_pct / base.nominal_pct:.2f} "
              "of the load above)")  # fmt: skip
        out[f"{name}_thinned"] = {"nominal_pct": round(thinned.nominal_pct, 2),
                                  "worst_pct": round(thinned.worst_pct, 2)}  # fmt: skip
    if args.record is not None:
        if not args.record.exists():
            print(f"orac bench bus: {args.record}: no such recording", file=sys.stderr)
            return 1
        classes = recorded_frames(args.record)
        from protocol.generated import BY_KIND

        calc = sum(len(BY_KIND[k].tpdos) for k in crew_kinds("1x"))
        per_sync = classes.get("tpdo", 0) / max(classes.get("sync", 0), 1)
        print(f"  recorded single ({args.record}): {per_sync:.2f} TPDOs per SYNC vs {calc} calculated; all frames "
              f"{classes} (heartbeats and SDO run in wall time, SYNC may be slowed by --time-scale)")  # fmt: skip
        out["recorded_single_tpdos_per_sync"] = round(per_sync, 3)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
