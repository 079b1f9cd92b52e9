"""What every ``orac calibrate <kind>`` shares: the node's arguments, the report folder, the write over SDO.

A calibration tool fits a record a user made (a bench rig, poses, a grid) and may write the result into
the node (``--write``, through :func:`orac.gateway.sdo.write_to_node`, then 0x1010 store unless
``--no-store``); each kind's ``calibrate.py`` keeps its own fit, report and options.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from orac.gateway.sdo import write_to_node
from orac.protocol.crew import default_node_id
from orac.protocol.errors import CalibrationError
from orac.protocol.generated import BY_KIND

_INSTANCE = {"oar": "oar", "rower": "seat", "boat": "the boat"}  # what instance 1 of a kind's role is


def parser(kind: str, doc: str, record_help: str, write_help: str) -> argparse.ArgumentParser:
    """The parser of a tool that fits one record and ends with :func:`finish` (``doc``'s first paragraph its
    description): the record, ``--out`` (its report folder) and the node's arguments (:func:`add_node_arguments`);
    the tool adds its own."""
    p = argparse.ArgumentParser(prog=f"orac calibrate {kind}", description=doc.split("\n\n")[0])
    p.add_argument("record", type=Path, help=record_help)
    p.add_argument("--out", type=Path, default=None, help="report directory (default: beside the record)")
    add_node_arguments(p, kind, write_help)
    return p


def sayer(kind: str) -> Callable[[str], None]:
    """The tool's progress lines, on stderr: ``calibrate <kind>: <message>``."""

    def say(message: str) -> None:
        print(f"calibrate {kind}: {message}", file=sys.stderr, flush=True)

    return say


def add_node_arguments(p: argparse.ArgumentParser, kind: str, write_help: str) -> None:
    """``--write`` (``write_help``), ``--node-id`` (default: instance 1's id), ``--iface``, ``--no-store``,
    ``--json``."""
    p.add_argument("--write", action="store_true", help=write_help)
    one = _INSTANCE[BY_KIND[kind].role]
    p.add_argument("--node-id", type=lambda s: int(s, 0), default=default_node_id(kind),
                   help=f"{kind} node id (default {default_node_id(kind):#x}, {one} 1's; {one} n's is that "
                        "+ n - 1, src/orac/protocol/crew.py)")  # fmt: skip
    p.add_argument("--iface", default="vcan0", help="CAN interface for --write (default vcan0)")
    p.add_argument("--no-store", action="store_true", help="with --write: do not store (0x1010)")
    p.add_argument("--json", action="store_true", help="end with one JSON line of the results")


def error(kind: str, exc: Exception) -> int:
    """A tool's failure, said on stderr: exit status 1."""
    print(f"calibrate {kind}: error: {exc}", file=sys.stderr)
    return 1


def finish(kind: str, args: argparse.Namespace, say: Callable[[str], None], *, report: str,
           calibration: Mapping[str, Any], plot: Callable[[Path], None], parameters: Mapping[str, float | int],
           summary: Mapping[str, Any]) -> int:
    """After a fit from ``args.record``: the report folder (``args.out``, default beside the record):
    ``report.md`` (``report``, also printed), ``calibration.json`` and ``fit.png`` (``plot``; none where
    matplotlib is missing, said so); with ``--write`` the node's ``parameters``; with ``--json`` the
    ``summary`` as one JSON line. The tool's exit status."""
    out = args.out or args.record.parent / (args.record.stem + "-report")
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.md").write_text(report)
    (out / "calibration.json").write_text(json.dumps(calibration, indent=1))
    try:
        plot(out / "fit.png")
        say(f"report and plot in {out}/ (report.md, fit.png)")
    except ImportError:
        say(f"report in {out}/report.md (matplotlib missing: no plot)")
    print(report)
    if not write(kind, args, parameters, say):
        return 1
    if args.json:
        print(json.dumps(summary))
    return 0


def write(kind: str, args: argparse.Namespace, parameters: Mapping[str, float | int],
          say: Callable[[str], None]) -> bool:
    """With ``--write``: the parameters into the node over SDO, read back, stored. False (said on stderr) when
    the node refused or did not answer."""
    if not args.write:
        return True
    try:
        write_to_node(kind, args.node_id, parameters, args.iface, not args.no_store, say)
    except CalibrationError as exc:
        error(kind, exc)
        return False
    return True
