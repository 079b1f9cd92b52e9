"""The Zenoh session every ORAC process opens: a peer on explicit endpoints.

Boat and shore both use it (they meet only through src/orac/protocol/ and the wire).
No multicast scouting (radio links and sandboxes have none), and connecting
is retried at least once a second for ever, because a radio link comes and goes.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import zenoh


def peer_config(*, listen: Sequence[str] = (), connect: Sequence[str] = ()) -> zenoh.Config:
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps("peer"))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("listen/endpoints", json.dumps(list(listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(connect)))
    conf.insert_json5("connect/retry", json.dumps({"period_init_ms": 250, "period_max_ms": 1000,
                                                   "period_increase_factor": 1.5}))
    return conf
