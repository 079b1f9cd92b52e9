"""``orac bench sim``: how many times faster than real time the simulator generates a single, a quad and an eight."""

from __future__ import annotations

import argparse
import sys

import orac.sim.bench


def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(prog="orac bench sim", description=__doc__.strip().strip("`")).parse_args(argv)
    orac.sim.bench.main()
    return 0


if __name__ == "__main__":
    sys.exit(main())
