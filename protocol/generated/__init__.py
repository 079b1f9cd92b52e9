"""Decoding tables of every node kind, by kind.

Generated from protocol/nodes/*.toml by protocol/generate.py: do not edit.
"""

from protocol.generated.seat import TABLES as SEAT
from protocol.tables import NodeTables

__all__ = ['BY_KIND', 'SEAT']

BY_KIND: dict[str, NodeTables] = {
    'seat': SEAT,
}
