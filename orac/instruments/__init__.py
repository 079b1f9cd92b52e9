"""The instruments the demo runs, each judged against the simulator's truth.

One module per node kind (``orac/instruments/<kind>.py``) provides:

``KIND``
    the node kind (``protocol/nodes/<kind>.toml``, ``build/host/bin/orac-node-<kind>``).
``node_parameters(user_dir, setup, instance) -> dict``
    the node's configuration for this boat, as its user would set it, from
    what a user has only: ``setup.json`` (``setup``: the rig as measured,
    data-sheet values) and the records under ``calibration/`` (bench rigs,
    in-boat poses, rest and tare recordings, a measured course), fitted
    exactly as ``orac calibrate`` does it. Never the truth (``scenario.json``,
    ``truth.parquet``). Written over SDO by the gateway.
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

    def node_parameters(self, user_dir: Path, setup: dict[str, Any], instance: int) -> dict[str, float | int]: ...

    def evaluate(self, shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]: ...


INSTRUMENTS: dict[str, ModuleType] = {m.KIND: m for m in (seat, oarlock, stretcher, oarangle, boat, hr)}


def node_configs(user_dir: Path, setup: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """The ``nodes`` table of the boat's gateway configuration, built from what the user has only."""
    from sim.output import read_setup

    setup = read_setup(user_dir) if setup is None else setup
    return [{"kind": n["kind"], "instance": int(n["instance"]), "node_id": int(n["node_id"]),
             "parameters": INSTRUMENTS[n["kind"]].node_parameters(user_dir, setup, int(n["instance"]))}
            for n in setup["nodes"] if n["kind"] in INSTRUMENTS]
