"""Where a source checkout keeps what the Python package does not ship: the C build, the venv, the nodes.

``ROOT`` is the checkout (``src/orac/repo.py`` is two folders below it). An installed package
(``pip install '.[gateway]'`` on a boat computer) has no checkout: nothing it runs there reads these.
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build"
HOST_BIN = BUILD / "host" / "bin"
M4F_BUILD = BUILD / "m4f"
VENV_BIN = ROOT / ".venv" / "bin"
