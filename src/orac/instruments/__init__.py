"""The instruments: one package per node kind, found through one registry by the demo, ``orac calibrate``
and ``orac evaluate`` (the gateway needs none of it; it runs on a boat).

``src/orac/instruments/<kind>/`` holds everything of one instrument's Python beside its wire description
(``src/orac/protocol/nodes/<kind>.toml``) and its firmware (``nodes/apps/<kind>``):

* ``__init__.py``: the interface below (configuration from the user's side, evaluation against truth);
* ``calibrate.py``: its calibration fit and ``orac calibrate <kind>`` (oarlock, stretcher, oarangle, boat);
* ``reference.py``: the numpy reference of the node's estimator (the C is checked against it on shared
  vectors; ``orac evaluate`` runs it offline).

Its sensor and field models stay in ``src/orac/sim/`` (``src/orac/sim/sensors.py``, ``src/orac/sim/field.py``): the
simulator is the world, not the estimator's mirror, and the estimator's package does not import it.

Each package provides:

``KIND``
    the node kind (``src/orac/protocol/nodes/<kind>.toml``, ``build/host/bin/orac-node-<kind>``).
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
from orac.sim.output import Manifest, read_setup


class Instrument(Protocol):
    KIND: str

    def node_parameters(self, user_dir: Path, setup: dict[str, Any], instance: int) -> dict[str, float | int]: ...

    def evaluate(self, shore_dir: Path, sim_dir: Path, manifest: Manifest) -> dict[str, Any]: ...


INSTRUMENTS: dict[str, ModuleType] = {m.KIND: m for m in (seat, oarlock, stretcher, oarangle, boat, hr)}
# ``orac calibrate KIND``: the module whose main() fits and stores that instrument's calibration
CALIBRATIONS: dict[str, str] = {k: f"orac.instruments.{k}.calibrate" for k in ("oarlock", "stretcher", "oarangle",
                                                                            "boat")}


def node_configs(user_dir: Path, setup: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """The ``nodes`` table of the boat's gateway configuration, built from what the user has only."""
    setup = read_setup(user_dir) if setup is None else setup
    return [{"kind": n["kind"], "instance": int(n["instance"]), "node_id": int(n["node_id"]),
             "parameters": INSTRUMENTS[n["kind"]].node_parameters(user_dir, setup, int(n["instance"]))}
            for n in setup["nodes"] if n["kind"] in INSTRUMENTS]
