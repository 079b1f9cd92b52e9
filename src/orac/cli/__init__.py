"""``orac``: the command line of the whole system.

Each subcommand belongs to one part (sandbox, sim, node, gateway, shore) and
``demo`` runs them together as one simulated session.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from orac import sandbox
from orac.protocol.crew import BOAT_TYPES


def _cmd_sandbox(args: argparse.Namespace) -> int:
    command = list(args.command)
    if command and command[0] == "--":
        command = command[1:]
    try:
        return sandbox.run(command)
    except sandbox.SandboxError as exc:
        print(f"orac sandbox: {exc}", file=sys.stderr)
        return 125


def _cmd_sim(args: argparse.Namespace) -> int:
    import orac.sim.cli

    return orac.sim.cli.main(list(args.rest))


def _cmd_demo(args: argparse.Namespace) -> int:
    from orac.cli import demo

    return demo.main(args)


def _cmd_gateway(args: argparse.Namespace) -> int:
    from orac.gateway import cli as gateway_cli

    return gateway_cli.main(list(args.rest))


def _cmd_shore(args: argparse.Namespace) -> int:
    from orac.shore import cli as shore_cli

    return shore_cli.main(list(args.rest))


def _cmd_node(args: argparse.Namespace) -> int:
    from orac.sandbox import nodes

    return nodes.main(args)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="orac", description="ORAC: open rowing performance monitoring")
    sub = parser.add_subparsers(dest="command_name", required=True, metavar="COMMAND")

    p = sub.add_parser("sandbox", help="run a command where vcan0 exists (User-Mode Linux when the kernel lacks CAN)")
    p.add_argument("command", nargs=argparse.REMAINDER, help="-- CMD [ARGS...]")
    p.set_defaults(func=_cmd_sandbox)

    p = sub.add_parser("demo", help="a simulated session of any boat type (default a single scull), end to end")
    p.add_argument("--seconds", type=float, default=30.0, help="session length (default 30)")
    p.add_argument("--json", action="store_true", help="end with one JSON object summarising the run")
    p.add_argument("--out", default=None, help="directory for the session (default runs/demo-<time>)")
    p.add_argument("--seed", type=int, default=2027,
                   help="simulator seed (default 2027: held out from the tuning seeds, docs/field.md)")
    p.add_argument("--rate", type=float, default=34.0, help="stroke rate, strokes per minute")
    p.add_argument("--boat", default="demo", help="boat id on the Zenoh key space")
    p.add_argument("--boat-type", default="1x", choices=BOAT_TYPES,
                   help="boat type (src/orac/protocol/crew.py; default 1x): every node of that crew runs on the bus")
    p.add_argument("--second-accelerometer", action="store_true",
                   help="give each oar attitude node a second loom accelerometer half way to the pin and use the "
                        "two-accelerometer cancellation (eq. 4.87) instead of the filter's rotational term")
    from orac.sim.field import add_arguments

    add_arguments(p)
    p.add_argument("--no-sandbox", action="store_true", help="run here even if vcan0 is missing (fails)")
    p.add_argument("--time-scale", type=float, default=None,
                   help="run the bus this many times slower than real time (default: 1 natively, more inside "
                        "User-Mode Linux, whose one virtual CPU carries every node, the gateway and shore)")
    p.add_argument("--node-processes", choices=("per-node", "per-rower"), default="per-node",
                   help="the C nodes one process each (default) or one process per rower (orac-node-multi, at "
                        "most one node of a kind each: an eight in 8 processes; docs/sandbox.md)")
    p.add_argument("--target", choices=("host", "qemu"), default="host",
                   help="host: the nodes' Linux builds; qemu: their firmware images on QEMU's netduinoplus2 "
                        "(orac node KIND --target qemu), the kinds --emulate names (default host)")
    p.add_argument("--emulate", default=None,
                   help="with --target qemu: the node kinds to emulate, comma-separated (default every kind; "
                        "the others run their host builds)")
    p.set_defaults(func=_cmd_demo)

    for name, func, text in (
        ("sim", _cmd_sim, "write a simulated session (truth and node stimulus)"),
        ("gateway", _cmd_gateway, "run the boat gateway (CANopen master, recorder, Zenoh publisher)"),
        ("shore", _cmd_shore, "run the shore station (Zenoh subscriber and recorder)"),
        ("calibrate", _cmd_calibrate, "calibrate an instrument from rig data and store it in the node"),
        ("bench", _cmd_bench, "run the benchmarks (all, or one by name)"),
        ("evaluate", _cmd_evaluate, "held-out evaluation over seeds and rates against truth (offline estimators)"),
        ("squad", _cmd_squad, "make or show a squad's keys, certificates and access rules"),
        ("sessions", _cmd_sessions, "list, export (CSV, Parquet) and re-process recorded sessions"),
        ("replay", _cmd_replay, "play a recorded raw CAN log back onto a bus"),
        ("dashboard", _cmd_dashboard, "serve the coach's live web dashboard over a shore store"),
        ("export", _cmd_export, "export a sealed shore session (rowingdata CSV, NK LiNK CSV, FIT, Parquet)"),
        ("report", _cmd_report, "write a self-contained HTML report of a sealed shore session"),
        ("store", _cmd_store, "the shore store: import, seal, sessions, query, publish to PostgreSQL"),
    ):
        p = sub.add_parser(name, help=text, add_help=False)
        p.add_argument("rest", nargs=argparse.REMAINDER)
        p.set_defaults(func=func)

    p = sub.add_parser("node", help="run the host build of a node on vcan0")
    p.add_argument("kind", help="node kind, e.g. seat")
    p.add_argument("--node-id", type=int, default=None, help="CANopen node id (default: the kind's default)")
    p.add_argument("--stimulus", default=None, help="stimulus file from orac sim (default: idle, flagged absent)")
    p.add_argument("--iface", default="vcan0", help="CAN interface (default vcan0)")
    p.add_argument("--nv", default=None,
                   help="the node's store file for 0x1010/0x1011 (default build/host/nv/KIND-ID.nv, "
                        "-ID.qemu.nv for --target qemu); 'none' for a node without storage")
    p.add_argument("--target", choices=("host", "qemu"), default="host",
                   help="host: the Linux build; qemu: the firmware image on QEMU's netduinoplus2 (STM32F405), "
                        "its CAN over USART1 as SLCAN bridged to the interface (default host)")
    p.set_defaults(func=_cmd_node)
    return parser


def _module_main(module: str, argv: list[str]) -> int:
    """Run ``module.main(argv)``; a clear message when that part is not installed."""
    import importlib

    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name != module:
            raise
        print(f"orac: {module.replace('orac.', '').replace('_', ' ')} is not available in this build", file=sys.stderr)
        return 2
    result: int = mod.main(argv)
    return result


def _cmd_calibrate(args: argparse.Namespace) -> int:
    rest = list(args.rest)
    if not rest or rest[0].startswith("-"):
        print("usage: orac calibrate KIND [OPTIONS]   (KIND: oarlock, stretcher, oarangle, boat)", file=sys.stderr)
        return 2
    from orac.instruments import CALIBRATIONS

    if rest[0] not in CALIBRATIONS:
        print(f"orac calibrate: no calibration for {rest[0]!r}; choose one of {', '.join(CALIBRATIONS)}",
              file=sys.stderr)
        return 2
    return _module_main(CALIBRATIONS[rest[0]], rest[1:])


def _cmd_bench(args: argparse.Namespace) -> int:
    """``orac bench NAME [OPTIONS]``: a benchmark module of its own (src/orac/bench/NAME.py) with its options;
    otherwise the registry (src/orac/bench/__init__.py): all, or the benchmarks named."""
    import importlib.util

    rest = list(args.rest)
    name = rest[0].replace("-", "_") if rest and not rest[0].startswith("-") else ""
    module = f"orac.bench.{name}" if name and name not in ("synthetic", "crewstream") else ""
    if module and importlib.util.find_spec(module):
        return _module_main(module, rest[1:])
    return _module_main("orac.bench", rest)


def _cmd_evaluate(args: argparse.Namespace) -> int:
    return _module_main("orac.cli.evaluate", list(args.rest))


def _cmd_squad(args: argparse.Namespace) -> int:
    return _module_main("orac.cli.squad", list(args.rest))


def _cmd_sessions(args: argparse.Namespace) -> int:
    return _module_main("orac.cli.sessions", list(args.rest))


def _cmd_replay(args: argparse.Namespace) -> int:
    return _module_main("orac.cli.replay", list(args.rest))


def _cmd_dashboard(args: argparse.Namespace) -> int:
    return _module_main("orac.shore.dashboard", list(args.rest))


def _cmd_export(args: argparse.Namespace) -> int:
    return _module_main("orac.shore.export", list(args.rest))


def _cmd_report(args: argparse.Namespace) -> int:
    return _module_main("orac.shore.report", list(args.rest))


def _cmd_store(args: argparse.Namespace) -> int:
    return _module_main("orac.shore.storecli", list(args.rest))


PASS_THROUGH: dict[str, Callable[[argparse.Namespace], int]] = {
    "sim": _cmd_sim, "gateway": _cmd_gateway, "shore": _cmd_shore, "calibrate": _cmd_calibrate, "bench": _cmd_bench,
    "evaluate": _cmd_evaluate,
    "squad": _cmd_squad, "sessions": _cmd_sessions, "replay": _cmd_replay, "dashboard": _cmd_dashboard,
    "export": _cmd_export, "report": _cmd_report, "store": _cmd_store,
}


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in PASS_THROUGH:  # these parse their own options (argparse REMAINDER would not)
        return PASS_THROUGH[argv[0]](argparse.Namespace(rest=argv[1:]))
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    return func(args)


if __name__ == "__main__":
    sys.exit(main())
