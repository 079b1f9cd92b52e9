"""A new kind's stimulus (nodes/README.md, "Adding a kind"; the interface: :mod:`orac.sim.stimulus`): the raw
codes its host build reads, from the simulated world. Simulator code kept in the kind's folder: loaded by the
simulator from this path, it imports only numpy, ``orac.protocol`` and ``orac.sim``. As it stands: the oar's
handle force through an ideal 0.1 N/code converter, one column per its TOML's ``stimulus_columns``."""

from __future__ import annotations

from typing import Any

import numpy as np

from orac.sim import sensors as sn
from orac.sim.stimulus import World

KIND = "@kind@"
FORCE_LSB_N = 0.1  # the converter's step (the simulator's own value: the node's is its 0x2100:1)
SCALINGS = {"force_code": f"int16, force_n = code * {FORCE_LSB_N!r}"}  # the manifest's scalings.<kind>
TRUTH = {"force": "oar{n}_handle_force_n"}  # PDO value -> the truth it estimates ({n} the instance)


def setup(suite: sn.SensorSuite) -> dict[str, Any]:
    """Its setup.json entries: data-sheet values a user knows (none here)."""
    return {}


def stimulate(w: World, o: int) -> None:
    """Node ``<kind><o>``'s stimulus file; a "rower" kind gets the seat number, reads ``w.rower(s)`` and
    ``w.traj``; a "boat" kind reads ``w.f_boat``, ``w.b_boat`` and the boat's truth columns."""
    oar = w.oar(o)
    force = w.late(oar.f_hand, f"{KIND}-{o}")  # sampled at the node's latched SYNC
    codes = np.clip(np.round(force / FORCE_LSB_N), -32768, 32767).astype(np.int64)
    w.stimulus(KIND, o, {"force_code": (codes, "code")}, f"force LSB {FORCE_LSB_N!r} N")
