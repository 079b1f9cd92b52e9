"""Decoding tables of the seat node.

Generated from src/orac/protocol/nodes/seat.toml by src/orac/protocol/generate.py: do not edit.
"""

from orac.protocol.tables import Field, NodeTables, Parameter, PdoLayout

TABLES = NodeTables(
    kind='seat',
    default_node_id=0x20,
    product_code=0x0005,
    tpdos=(
        PdoLayout(1, 0x180, '<BBhhh', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('status', 0x2000, 2, 1.0, '', 'seat_status'),
            Field('position', 0x2000, 3, 0.0001, 'm', None),
            Field('velocity', 0x2000, 4, 0.0001, 'm/s', None),
            Field('acceleration', 0x2000, 5, 0.001, 'm/s^2', None),
        )),
        PdoLayout(2, 0x280, '<Bi', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('encoder_counts', 0x2000, 6, 1.0, 'counts', None),
        )),
    ),
    parameters=(
        Parameter('encoder_scale', 0x2100, 1, 'REAL32', '<f', 0.0001, 1e-07, 0.1, 'm/count'),
        Parameter('natural_frequency', 0x2100, 2, 'REAL32', '<f', 4.0, 0.01, 100.0, 'rad/s'),
        Parameter('damping_ratio', 0x2100, 3, 'REAL32', '<f', 0.0001, 0.0, 10.0, '1'),
        Parameter('process_noise_q', 0x2100, 4, 'REAL32', '<f', 1000000.0, 0.0, 1000000000000.0, 'm^2/s^7'),
        Parameter('measurement_noise_r', 0x2100, 5, 'REAL32', '<f', 1e-09, 1e-15, 1.0, 'm^2'),
        Parameter('sample_period', 0x2100, 6, 'UNSIGNED32', '<I', 10000, 100, 1000000, 'us'),
        Parameter('smoother_lag', 0x2100, 7, 'UNSIGNED8', '<B', 1, 0, 1, 'samples'),
        Parameter('gain_mode', 0x2100, 8, 'UNSIGNED8', '<B', 0, 0, 1, '1'),
        Parameter('maximum_speed', 0x2100, 9, 'REAL32', '<f', 5.0, 0.1, 100.0, 'm/s'),
    ),
    flags={
        'seat_status': {
            0: 'sensor_absent',
            1: 'encoder_jump',
            2: 'saturated',
            3: 'filter_reset',
        },
    },
    role='rower',
    firmware=True,
    large_crew_tpdo_every={},
)
