"""CAN bus load of a boat's configuration, from the protocol tables (DESIGN §10: an eight, ~40 nodes, at
100 Hz within 60 % of a 1 Mbit/s bus).

Per SYNC period the bus carries the SYNC frame and every node's TPDOs (all transmission type 1: one per
SYNC); besides, each node's heartbeat (1 byte, every ``heartbeat_ms``) and the gateway's TIME frame (6
bytes, once a second). A classic CAN frame with an 11-bit identifier and n data bytes is 47 + 8n bits
(SOF, identifier, RTR, IDE, r0, DLC, data, CRC and its delimiter, ACK, EOF, intermission); bit stuffing
adds one bit after five equal ones among the 34 + 8n bits from SOF to the CRC, at most (33 + 8n) // 4.
The nominal figure counts no stuff bits, the worst case the most there can be.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from protocol.crew import crew_for
from protocol.generated import BY_KIND

TIME_PERIOD_S = 1.0  # the gateway's TIME producer (gateway/session.py)
TIME_BYTES = 6
HEARTBEAT_BYTES = 1
SYNC_BYTES = 0


def frame_bits(data_bytes: int, worst_case: bool = False) -> int:
    """Bits on the wire of one classic CAN frame, 11-bit identifier (interframe space included)."""
    if not 0 <= data_bytes <= 8:
        raise ValueError(f"a classic CAN frame carries 0 to 8 data bytes, not {data_bytes}")
    bits = 47 + 8 * data_bytes
    return bits + ((33 + 8 * data_bytes) // 4 if worst_case else 0)


@dataclass(frozen=True)
class BusLoad:
    frames_per_s: float
    bits_per_s_nominal: float
    bits_per_s_worst: float
    bitrate: float

    @property
    def nominal_pct(self) -> float:
        return 100.0 * self.bits_per_s_nominal / self.bitrate

    @property
    def worst_pct(self) -> float:
        return 100.0 * self.bits_per_s_worst / self.bitrate

    def describe(self) -> str:
        return (f"{self.frames_per_s:,.0f} frames/s, {self.nominal_pct:.1f} % of {self.bitrate / 1e6:g} Mbit/s "
                f"(worst-case bit stuffing {self.worst_pct:.1f} %)")  # fmt: skip


def bus_load(kinds: Iterable[str | tuple[str, Mapping[int, int]]], sample_rate_hz: float, heartbeat_ms: float = 100.0,
             bitrate: float = 1e6, every: Mapping[str, Mapping[int, int]] | None = None) -> BusLoad:  # fmt: skip
    """Load of one node of each entry of ``kinds`` (repeat a kind for several instances) sampling on SYNC
    at ``sample_rate_hz``, with heartbeats every ``heartbeat_ms`` and the gateway's SYNC and TIME. A TPDO
    sent on every Nth SYNC only (the boat configuration's ``tpdo_every``) comes from ``every`` by kind, or
    per node as an entry ``(kind, {tpdo number: N})``."""
    if sample_rate_hz <= 0 or heartbeat_ms <= 0 or bitrate <= 0:
        raise ValueError("sample rate, heartbeat period and bitrate must be positive")
    frames: list[tuple[float, int]] = [(sample_rate_hz, SYNC_BYTES), (1.0 / TIME_PERIOD_S, TIME_BYTES)]
    for entry in kinds:
        kind, thinned = (entry, (every or {}).get(entry, {})) if isinstance(entry, str) else entry
        if kind not in BY_KIND:
            raise ValueError(f"unknown node kind {kind!r}; known: {', '.join(sorted(BY_KIND))}")
        frames += [(sample_rate_hz / thinned.get(pdo.number, 1), pdo.length) for pdo in BY_KIND[kind].tpdos]
        frames.append((1000.0 / heartbeat_ms, HEARTBEAT_BYTES))
    return BusLoad(
        frames_per_s=sum(rate for rate, _n in frames),
        bits_per_s_nominal=sum(rate * frame_bits(n) for rate, n in frames),
        bits_per_s_worst=sum(rate * frame_bits(n, worst_case=True) for rate, n in frames),
        bitrate=bitrate,
    )


# Secondary TPDOs a large crew can thin without losing a primary value of any sample: the oarlock's raw bridge
# code and tare state, the oar attitude node's quality figures (its status flags stay in TPDO 1, every sample).
# The seat's raw encoder counts (the boat-motion fusion's measurement) and the stretcher's centre of force y
# stay every SYNC.
THINNED_FOR_LARGE_CREWS: dict[str, dict[int, int]] = {"oarlock": {2: 10}, "oarangle": {2: 10}}


def crew_kinds(boat_type: str) -> list[str]:
    """The node kinds of a fully instrumented crew of ``boat_type`` (the crew model, protocol/crew.py)."""
    return crew_for(boat_type).kinds()
