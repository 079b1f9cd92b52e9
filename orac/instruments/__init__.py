"""The instruments the demo runs, each judged against the simulator's truth.

One module per node kind (``orac/instruments/<kind>.py``) provides:

``KIND``
    the node kind (``protocol/nodes/<kind>.toml``, ``build/host/bin/orac-node-<kind>``).
``node_parameters(sim_dir, manifest, instance) -> dict``
    the node's configuration for this boat, as its user would set it: for a
    force or attitude node the calibration fitted from the simulator's rig
    data, exactly as ``orac calibrate`` does it. Written over SDO by the gateway.
``evaluate(shore_dir, sim_dir, manifest) -> dict``
    error-against-truth figures for ``orac demo --json`` (keys named in the
    instrument's issue, e.g. ``seat_velocity_rms_error_m_s``).

Add a module to ``INSTRUMENTS`` and the demo runs that node for every
instance the scenario's manifest lists.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any, Protocol

from orac.instruments import boat, hr, oarangle, oarlock, seat, stretcher
from sim.output import Manifest


class Instrument(Protocol):
    KIND: str

    def node_parameters(self, sim_dir: Path, manifest: Manifest, instance: int) -> dict[str, float | int]: ...

    def evaluate(self, shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]: ...


INSTRUMENTS: dict[str, ModuleType] = {m.KIND: m for m in (seat, oarlock, stretcher, oarangle, boat, hr)}
