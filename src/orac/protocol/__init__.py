"""ORAC's one source of truth for what crosses the bus and the radio (DESIGN.md §1).

The data beside the code: each kind's wire description (``nodes/<kind>.toml``), the EDS files
generated from them (``eds/``) and the shared PDO test vectors (``vectors/``).
"""

from pathlib import Path

HERE = Path(__file__).resolve().parent
NODES_DIR = HERE / "nodes"
EDS_DIR = HERE / "eds"
VECTORS_DIR = HERE / "vectors"
