"""The Zenoh key space between boat and shore, and its payloads.

Gateway and shore meet only through this module and the wire.

=======================================  ==========  ======================================================
key                                      kind        payload (JSON, UTF-8)
=======================================  ==========  ======================================================
``orac/<boat>/sample/<node>``            put         one sample of one node per SYNC: ``seq`` (1-based SYNC
                                                     sequence of the session), ``sync_counter``, ``t`` (kernel
                                                     time of the SYNC, s), ``valid``, ``missing`` (PDOs that
                                                     did not arrive), ``values`` (physical units, see the
                                                     node's EDS/TOML), ``session``
``orac/<boat>/derived/<stream>``         put         gateway-derived streams (fusion, centre of mass) per SYNC
``orac/<boat>/stroke/<seat>``            put         per-stroke summaries
``orac/<boat>/status``                   put, 1 Hz   gateway status: node health, counters (heartbeat losses,
                                                     EMCY, SYNC gaps, bad PDOs, kernel drops), link backlog
``orac/<boat>/session``                  put         session events: ``start`` (``session``, ``nodes``,
                                                     ``samples_expected`` if known), ``end`` (final counts)
``orac/<boat>/history/<node>``           queryable   the boat's durable record: parameters ``session``,
                                                     ``from``, ``to`` (sequence numbers, inclusive); replies
                                                     with batches ``{"samples": [...]}`` of sample payloads
``orac/<boat>/ack/<shore>``              put         shore's progress: per node, the highest sequence below
                                                     which it holds everything (the boat's backlog view)
``orac/<boat>/command/<name>``           queryable   whitelisted commands from authorised coaches
=======================================  ==========  ======================================================

Sample payloads are the recorded samples, so a live sample and one fetched
from history are the same bytes.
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


HISTORY_BATCH = 500  # samples per history reply
