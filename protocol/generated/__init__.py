"""Decoding tables of every node kind, by kind.

Generated from protocol/nodes/*.toml by protocol/generate.py: do not edit.
"""

from protocol.generated.boat import TABLES as BOAT
from protocol.generated.hr import TABLES as HR
from protocol.generated.oarangle import TABLES as OARANGLE
from protocol.generated.oarlock import TABLES as OARLOCK
from protocol.generated.seat import TABLES as SEAT
from protocol.generated.stretcher import TABLES as STRETCHER
from protocol.tables import NodeTables

__all__ = ['BOAT', 'BY_KIND', 'HR', 'OARANGLE', 'OARLOCK', 'SEAT', 'STRETCHER']

BY_KIND: dict[str, NodeTables] = {
    'boat': BOAT,
    'hr': HR,
    'oarangle': OARANGLE,
    'oarlock': OARLOCK,
    'seat': SEAT,
    'stretcher': STRETCHER,
}
