"""The Zenoh key space between boat and shore, and its payloads.

Gateway and shore meet only through this module and the wire.

=======================================  ==========  ======================================================
key                                      kind        payload
=======================================  ==========  ======================================================
``orac/<boat>/sync``                     put         binary (src/orac/protocol/wire.py): one message per SYNC with
                                                     every stream of the boat, each node's TPDOs as on the
                                                     bus; decoded with the session's schema to one payload
                                                     per stream: ``seq`` (1-based SYNC sequence), ``sync_counter``,
                                                     ``t`` (kernel time of the SYNC, s), ``valid``, ``missing``
                                                     (PDOs that did not arrive), ``values`` (physical units,
                                                     the node's EDS/TOML), ``session``, ``sync_missed`` when
                                                     the gateway did not see that SYNC
``orac/<boat>/sample/<node>``            put         (JSON) reserved: per-node samples of earlier versions
``orac/<boat>/derived/<stream>``         put         gateway-derived streams (fusion, centre of mass) per SYNC
``orac/<boat>/stroke/<seat>``            put         per-stroke summaries
``orac/<boat>/status``                   put, 1 Hz   gateway status: node health, counters (heartbeat losses,
                                                     EMCY, SYNC gaps, bad PDOs, kernel drops), link backlog
``orac/<boat>/session``                  put         (JSON) session events: ``start`` (``session``, ``nodes``,
                                                     ``samples_expected`` if known, ``schema``: the wire
                                                     schema, ``layout``: the crew model's seats, oars,
                                                     sides and nodes, src/orac/protocol/crew.py ``describe``, or
                                                     null without a boat type), ``end`` (final counts)
``orac/<boat>/history/*``                queryable   the boat's durable record: parameter ``session``, payload
                                                     ``{"ranges": [[first, last], ...]}``; binary replies
                                                     (wire.pack_history) of recorded SYNC messages, the last
                                                     ``final`` with ``recorded_upto``; on ``history/schema``
                                                     the session's wire schema (JSON)
``orac/<boat>/ack/<shore>``              put         shore's progress: per node, the highest sequence below
                                                     which it holds everything (the boat's backlog view)
``orac/<boat>/command/<name>``           queryable   whitelisted commands from authorised coaches
=======================================  ==========  ======================================================

A live SYNC message and one fetched from history are the same bytes, the ones recorded.
"""

from __future__ import annotations

ROOT = "orac"
SEGMENT_OK = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_")


def check_segment(name: str, what: str) -> str:
    if not name or not set(name) <= SEGMENT_OK:
        raise ValueError(f"{what} {name!r}: a key segment is letters, digits, '-' or '_'")
    return name


def boat_prefix(boat: str) -> str:
    return f"{ROOT}/{check_segment(boat, 'boat')}"


def sync_key(boat: str) -> str:
    return f"{boat_prefix(boat)}/sync"


def schema_key(boat: str) -> str:
    return f"{boat_prefix(boat)}/history/schema"


def sample_key(boat: str, node: str) -> str:
    return f"{boat_prefix(boat)}/sample/{check_segment(node, 'node')}"


def derived_key(boat: str, stream: str) -> str:
    return f"{boat_prefix(boat)}/derived/{check_segment(stream, 'stream')}"


def stroke_key(boat: str, seat: str) -> str:
    return f"{boat_prefix(boat)}/stroke/{check_segment(seat, 'seat')}"


def status_key(boat: str) -> str:
    return f"{boat_prefix(boat)}/status"


def session_key(boat: str) -> str:
    return f"{boat_prefix(boat)}/session"


def history_key(boat: str, node: str) -> str:
    return f"{boat_prefix(boat)}/history/{check_segment(node, 'node')}"


def ack_key(boat: str, shore: str) -> str:
    return f"{boat_prefix(boat)}/ack/{check_segment(shore, 'shore')}"


def command_key(boat: str, name: str) -> str:
    return f"{boat_prefix(boat)}/command/{check_segment(name, 'command')}"


def boat_of(key: str) -> str:
    parts = key.split("/")
    if len(parts) < 3 or parts[0] != ROOT:
        raise ValueError(f"{key!r} is not an ORAC key")
    return parts[1]


HISTORY_BATCH = 500  # SYNC messages per history reply
