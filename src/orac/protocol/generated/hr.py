"""Decoding tables of the hr node.

Generated from src/orac/protocol/nodes/hr.toml by src/orac/protocol/generate.py: do not edit.
"""

from orac.protocol.tables import Field, NodeTables, Parameter, PdoLayout

TABLES = NodeTables(
    kind='hr',
    default_node_id=0x60,
    product_code=0x0007,
    tpdos=(
        PdoLayout(1, 0x180, '<BBHHH', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('status', 0x2000, 2, 1.0, '', 'hr_status'),
            Field('heart_rate', 0x2000, 3, 0.01, '1/min', None),
            Field('beat_interval', 0x2000, 4, 0.0001, 's', None),
            Field('beats_accepted', 0x2000, 5, 1.0, 'beats', None),
        )),
    ),
    parameters=(
        Parameter('minimum_interval', 0x2100, 1, 'REAL32', '<f', 0.25, 0.1, 2.0, 's'),
        Parameter('maximum_interval', 0x2100, 2, 'REAL32', '<f', 2.0, 0.3, 5.0, 's'),
        Parameter('maximum_change', 0x2100, 3, 'REAL32', '<f', 0.3, 0.01, 10.0, '1'),
        Parameter('beat_timeout', 0x2100, 4, 'REAL32', '<f', 3.0, 0.5, 60.0, 's'),
        Parameter('sample_period', 0x2100, 5, 'UNSIGNED32', '<I', 10000, 100, 1000000, 'us'),
    ),
    flags={
        'hr_status': {
            0: 'sensor_absent',
            1: 'interval_rejected',
            2: 'new_beat',
            3: 'beat_timeout',
            4: 'saturated',
        },
    },
    role='rower',
    firmware=True,
    large_crew_tpdo_every={},
)
