"""Zenoh publishing of assembled samples and session events.

Key space (per boat): ``orac/<boat>/sample/<node>`` carries one JSON
object per SYNC per node; ``orac/<boat>/session`` carries session events
(``start``, ``end`` with the counts shore needs to know it has everything).
Publishers are reliable with congestion control ``BLOCK``: Zenoh's default
``DROP`` loses samples silently under load.
"""

from __future__ import annotations

import json
import time
from typing import Any

import zenoh

from gateway.assembler import Record


def key_prefix(boat: str) -> str:
    return f"orac/{boat}"


def session_config(listen: tuple[str, ...] = (), connect: tuple[str, ...] = ()) -> zenoh.Config:
    """A peer on explicit endpoints, without multicast scouting (radio links and sandboxes have none)."""
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps("peer"))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("listen/endpoints", json.dumps(list(listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(connect)))
    return conf


class SamplePublisher:
    def __init__(self, session: zenoh.Session, boat: str, node_names: list[str]) -> None:
        self._session = session
        self.prefix = key_prefix(boat)
        opts: dict[str, Any] = {
            "congestion_control": zenoh.CongestionControl.BLOCK,
            "reliability": zenoh.Reliability.RELIABLE,
        }
        self._samples = {n: session.declare_publisher(f"{self.prefix}/sample/{n}", **opts) for n in node_names}
        self._events = session.declare_publisher(f"{self.prefix}/session", **opts)
        self.published = 0

    def wait_for_subscribers(self, timeout_s: float) -> bool:
        """True once every sample key has a subscriber (or False after ``timeout_s``)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            # the stubs say bool; zenoh 1.x returns a MatchingStatus with .matching
            if all(bool(getattr(p.matching_status, "matching", p.matching_status)) for p in self._samples.values()):
                return True
            time.sleep(0.05)
        return False

    def record(self, rec: Record) -> None:
        for name, pub in self._samples.items():
            s = rec.samples.get(name)
            missing = [m for m in rec.missing if m.startswith(name + ".")]
            payload = {
                "seq": rec.sequence,
                "sync_counter": rec.sync_counter,
                "t": rec.sync_time_s,
                "valid": s is not None and not missing,
                "missing": missing,
                "values": s.values if s else {},
            }
            pub.put(json.dumps(payload, separators=(",", ":")))
            self.published += 1

    def event(self, event: str, **fields: Any) -> None:
        self._events.put(json.dumps({"event": event, **fields}, separators=(",", ":")))

    def close(self) -> None:
        for p in self._samples.values():
            p.undeclare()
        self._events.undeclare()
