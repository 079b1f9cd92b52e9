"""Derived streams: quantities the gateway computes from each assembled record.

A processor sees every record once, in sequence order, and returns the
values of its stream for that SYNC (or None when it has nothing yet). Its
stream is recorded and published like a node's samples, under its
``name`` (``orac/<boat>/sample/<name>``), so shore, history and exports
treat it the same way.
"""

from __future__ import annotations

import importlib
from typing import Protocol

from gateway.assembler import NodeSample, Record
from gateway.config import GatewayConfig


class DerivedProcessor(Protocol):
    name: str

    def process(self, record: Record) -> dict[str, float] | None: ...


def processors_for(config: GatewayConfig) -> list[DerivedProcessor]:
    """Every derived stream this boat's configuration calls for."""
    found: list[DerivedProcessor] = []
    try:
        fusion = importlib.import_module("gateway.fusion")
    except ModuleNotFoundError:  # fusion arrives with the boat-motion issue
        return found
    found.extend(fusion.processors(config))
    return found


def apply(processors: list[DerivedProcessor], record: Record) -> None:
    """Run each processor on ``record`` and attach its stream to it."""
    for p in processors:
        values = p.process(record)
        if values is not None:
            record.samples[p.name] = NodeSample(p.name, dict(values))
