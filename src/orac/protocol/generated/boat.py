"""Decoding tables of the boat node.

Generated from src/orac/protocol/nodes/boat.toml by src/orac/protocol/generate.py: do not edit.
"""

from orac.protocol.tables import Field, NodeTables, Parameter, PdoLayout

TABLES = NodeTables(
    kind='boat',
    default_node_id=0x10,
    product_code=0x0006,
    tpdos=(
        PdoLayout(1, 0x180, '<BBhi', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('status', 0x2000, 2, 1.0, '', 'boat_status'),
            Field('surge_acceleration', 0x2000, 3, 0.001, 'm/s^2', None),
            Field('distance', 0x2000, 4, 0.001, 'm', None),
        )),
    ),
    parameters=(
        Parameter('impeller_constant', 0x2100, 1, 'REAL32', '<f', 0.11, 0.0001, 10.0, 'm/pulse'),
        Parameter('accelerometer_lsb', 0x2100, 2, 'REAL32', '<f', 0.0011971008, 1e-06, 1.0, 'm/s^2/code'),
        Parameter('accelerometer_offset_x', 0x2100, 3, 'REAL32', '<f', 0.0, -5.0, 5.0, 'm/s^2'),
        Parameter('accelerometer_offset_y', 0x2100, 4, 'REAL32', '<f', 0.0, -5.0, 5.0, 'm/s^2'),
        Parameter('accelerometer_offset_z', 0x2100, 5, 'REAL32', '<f', 0.0, -5.0, 5.0, 'm/s^2'),
        Parameter('tilt_time_constant', 0x2100, 6, 'REAL32', '<f', 20.0, 0.0, 3600.0, 's'),
        Parameter('mounting_tilt', 0x2100, 7, 'REAL32', '<f', 0.0, -0.5, 0.5, 'rad'),
        Parameter('maximum_pulse_gap', 0x2100, 8, 'UNSIGNED32', '<I', 250000, 10000, 60000000, 'us'),
        Parameter('stuck_samples', 0x2100, 9, 'UNSIGNED16', '<H', 25, 2, 10000, 'samples'),
        Parameter('sample_period', 0x2100, 10, 'UNSIGNED32', '<I', 10000, 100, 1000000, 'us'),
    ),
    flags={
        'boat_status': {
            0: 'sensor_absent',
            1: 'accel_fault',
            2: 'impeller_stopped',
            3: 'pulse_missing',
            4: 'saturated',
            5: 'tilt_settling',
        },
    },
    role='boat',
    firmware=True,
    large_crew_tpdo_every={},
)
