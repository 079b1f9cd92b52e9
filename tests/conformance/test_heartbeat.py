"""Heartbeat producer (0x1017) and consumer (0x1016)."""

from __future__ import annotations

import struct

from tests.conformance.conftest import NODE_ID, Node

EMCY = 0x80 + NODE_ID


def test_producer_period_change_and_disable(node: Node) -> None:
    beats = node.frames(2.2, {0x700 + NODE_ID})
    assert len(beats) == 2
    assert abs(beats[1].timestamp - beats[0].timestamp - 1.0) < 0.1
    node.put(0x1017, 0, 100, 2)
    assert 8 <= len(node.frames(1.0, {0x700 + NODE_ID})) <= 12
    node.put(0x1017, 0, 0, 2)
    node.drain()
    assert node.frames(0.5, {0x700 + NODE_ID}) == []


def test_consumer_reports_a_lost_and_a_found_node(node: Node) -> None:
    node.put(0x1016, 1, (0x55 << 16) | 150, 4)
    for _ in range(3):
        node.send(0x755, [0x05])
        assert node.wait_for(EMCY, 0.1) is None
    lost = node.wait_for(EMCY, 1.0)
    assert lost is not None
    code, register = struct.unpack_from("<HB", bytes(lost.data))
    assert (code, register & 0x11, lost.data[3]) == (0x8130, 0x11, 0x55)
    node.send(0x755, [0x05])
    found = node.wait_for(EMCY, 1.0)
    assert found is not None and struct.unpack_from("<HB", bytes(found.data)) == (0x0000, 0)
    assert node.u(0x1003, 0) >= 1 and node.u(0x1003, 1) & 0xFFFF == 0x8130


def test_consumer_does_not_start_before_a_first_heartbeat(node: Node) -> None:
    node.put(0x1016, 2, (0x56 << 16) | 100, 4)
    assert node.wait_for(EMCY, 0.5) is None
