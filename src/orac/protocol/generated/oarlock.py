"""Decoding tables of the oarlock node.

Generated from src/orac/protocol/nodes/oarlock.toml by src/orac/protocol/generate.py: do not edit.
"""

from orac.protocol.tables import Field, NodeTables, Parameter, PdoLayout

TABLES = NodeTables(
    kind='oarlock',
    default_node_id=0x30,
    product_code=0x0006,
    tpdos=(
        PdoLayout(1, 0x180, '<BBhh', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('status', 0x2000, 2, 1.0, '', 'oarlock_status'),
            Field('pin_force', 0x2000, 3, 0.1, 'N', None),
            Field('sweep_angle', 0x2000, 4, 0.01, 'deg', None),
        )),
        PdoLayout(2, 0x280, '<BiB', (
            Field('sync_counter', 0x2000, 1, 1.0, '', None),
            Field('bridge_code', 0x2000, 5, 1.0, 'code', None),
            Field('tare_status', 0x2000, 6, 1.0, 'state', None),
        )),
    ),
    parameters=(
        Parameter('c0', 0x2100, 1, 'REAL32', '<f', 0.0, -2.5, 2.5, 'V'),
        Parameter('c1', 0x2100, 2, 'REAL32', '<f', 0.001, 1e-09, 1.0, 'V/N'),
        Parameter('c2', 0x2100, 3, 'REAL32', '<f', 0.0, -0.001, 0.001, 'V/N^2'),
        Parameter('calibrated_force_max', 0x2100, 4, 'REAL32', '<f', 800.0, 1.0, 10000.0, 'N'),
        Parameter('bridge_lsb', 0x2100, 5, 'REAL32', '<f', 2.980232238769531e-07, 1e-12, 1.0, 'V/code'),
        Parameter('sample_period', 0x2101, 1, 'UNSIGNED32', '<I', 10000, 100, 1000000, 'us'),
        Parameter('adc_samples_per_sync', 0x2101, 2, 'UNSIGNED8', '<B', 1, 1, 32, '1'),
        Parameter('anti_alias_cutoff', 0x2101, 3, 'REAL32', '<f', 40.0, 0.0, 100000.0, 'Hz'),
        Parameter('force_range_min', 0x2101, 4, 'REAL32', '<f', -500.0, -10000.0, 0.0, 'N'),
        Parameter('force_range_max', 0x2101, 5, 'REAL32', '<f', 2500.0, 1.0, 10000.0, 'N'),
        Parameter('sweep_enabled', 0x2101, 6, 'UNSIGNED8', '<B', 1, 0, 1, '1'),
        Parameter('sweep_lsb', 0x2101, 7, 'REAL32', '<f', 0.00457763671875, 1e-09, 10.0, 'deg/code'),
        Parameter('sweep_zero_code', 0x2101, 8, 'REAL32', '<f', 32768.0, 0.0, 65535.0, 'code'),
        Parameter('sweep_offset', 0x2101, 9, 'REAL32', '<f', 0.0, -90.0, 90.0, 'deg'),
        Parameter('tare_command', 0x2102, 1, 'UNSIGNED8', '<B', 0, 0, 1, '1'),
        Parameter('tare_window', 0x2102, 2, 'UNSIGNED16', '<H', 50, 1, 60000, 'samples'),
        Parameter('tare_max_offset', 0x2102, 3, 'REAL32', '<f', 100.0, 0.1, 2500.0, 'N'),
        Parameter('tare_max_variation', 0x2102, 4, 'REAL32', '<f', 20.0, 0.1, 2500.0, 'N'),
    ),
    flags={
        'oarlock_status': {
            0: 'sensor_absent',
            1: 'saturated',
            2: 'out_of_range',
            3: 'extrapolated',
            4: 'taring',
            5: 'tare_refused',
            6: 'sweep_absent',
            7: 'not_calibrated',
        },
    },
    role='oar',
    firmware=True,
    large_crew_tpdo_every={2: 10},
)
