"""The emulator bridge's SLCAN lines (src/orac/sandbox/slcan_bridge.py), against the image's format (slcan.c)."""

from __future__ import annotations

import can
import pytest

from orac.sandbox.slcan_bridge import Taken, format_clock, format_frame, parse_line, stamp_us, window_from_env


def test_frames_round_trip() -> None:
    msg = can.Message(arbitration_id=0x605, data=bytes([0x40, 0x00, 0x10, 0, 0, 0, 0, 0]), is_extended_id=False)
    text = format_frame(msg)
    assert text == b"t60584000100000000000\r"
    back = parse_line(text.rstrip(b"\r"))
    assert isinstance(back, can.Message)
    assert back.arbitration_id == 0x605 and bytes(back.data) == bytes(msg.data)
    empty = parse_line(format_frame(can.Message(arbitration_id=0x080, data=b"", is_extended_id=False))[:-1])
    assert isinstance(empty, can.Message) and empty.arbitration_id == 0x080 and empty.dlc == 0


def test_acceptance_filter_line() -> None:
    assert parse_line(b"A000080605") == [0x000, 0x080, 0x605]
    assert parse_line(b"A") == []


def test_command_replies_are_not_frames() -> None:
    assert parse_line(b"V0101") is None
    assert parse_line(b"NORAC") is None


@pytest.mark.parametrize("line", [b"t6058400010000000000", b"t6059", b"A00008"])
def test_malformed_lines_are_errors(line: bytes) -> None:
    with pytest.raises(ValueError):
        parse_line(line)


def test_lines_taken_line() -> None:
    assert parse_line(b"K0000") == Taken(0)
    assert parse_line(b"KFFFF") == Taken(0xFFFF)
    with pytest.raises(ValueError):
        parse_line(b"K12")


def test_window_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ORAC_SLCAN_WINDOW", raising=False)
    assert window_from_env() == 0  # no bound: the line lags, nothing is dropped
    monkeypatch.setenv("ORAC_SLCAN_WINDOW", "32")
    assert window_from_env() == 32
    for bad in ("-1", "lots"):
        monkeypatch.setenv("ORAC_SLCAN_WINDOW", bad)
        with pytest.raises(ValueError):
            window_from_env()


def test_frames_carry_their_reception_stamp() -> None:
    """ORAC's extension (slcan.h): 8 hex digits of microseconds modulo 2^32 after the data; the image's
    parser takes exactly this line (nodes/tests/test_slcan.c, "t0801" "01" "0012D687")."""
    sync = can.Message(arbitration_id=0x080, data=[1], is_extended_id=False)
    assert format_frame(sync, 1234567) == b"t080101" b"0012D687\r"
    assert format_frame(sync) == b"t08010" b"1\r"  # without a stamp, as before
    full = can.Message(arbitration_id=0x7FF, data=bytes(range(8)), is_extended_id=False)
    assert format_frame(full, 0xFFFFFFFF) == b"t7FF80001020304050607FFFFFFFF\r"
    assert format_frame(can.Message(arbitration_id=0x080, data=b"", is_extended_id=False), 0) == b"t080000000000\r"


def test_stamps_are_microseconds_modulo_2_32() -> None:
    assert stamp_us(1.234567) == 1234567
    assert stamp_us(2**32 / 1e6) == 0
    assert stamp_us(1766350000.000001) == round(1766350000.000001 * 1e6) % 2**32  # an epoch time wraps
    assert stamp_us((2**32 + 5) / 1e6) == 5


def test_clock_lines() -> None:
    assert format_clock(0xDEADBEEF) == b"zDEADBEEF\r"
    assert format_clock(2**32 + 1) == b"z00000001\r"
    assert parse_line(b"z00000001") is None  # not a line the image sends; nothing to take if echoed


def test_the_bridge_sends_clock_lines_then_stamped_frames(monkeypatch: pytest.MonkeyPatch) -> None:
    """The bridge on a loopback TCP connection (QEMU's serial port) and python-can's virtual bus (no vcan in
    the unit tests): its clock burst first, each a ``z`` line of the clock msg.timestamp uses, then a frame
    stamped with its reception."""
    import socket
    import threading
    import time

    from orac.sandbox import slcan_bridge

    monkeypatch.setattr(slcan_bridge, "CLOCK_BURST", 3)
    monkeypatch.setattr(slcan_bridge, "CLOCK_SPACING_S", 0.001)
    server = socket.create_server(("127.0.0.1", 0))
    theirs = socket.create_connection(server.getsockname())
    ours, _ = server.accept()
    ours.settimeout(10.0)  # a bridge that sends nothing fails the test, not hangs it
    server.close()
    bus = can.Bus(interface="virtual", channel="stamp-test", receive_own_messages=False)
    master = can.Bus(interface="virtual", channel="stamp-test")
    stop = threading.Event()
    bridge = slcan_bridge.SlcanBridge(theirs, bus, stop, window=0)
    before = time.time()
    bridge.start()
    try:
        received = b""
        while received.count(b"\r") < 3:
            received += ours.recv(4096)
        bus.set_filters(None)
        sync = can.Message(arbitration_id=0x080, data=[7], is_extended_id=False)
        master.send(sync)
        while received.count(b"\r") < 4:
            received += ours.recv(4096)
    finally:
        stop.set()
        bridge.join(1.0)
        bus.shutdown()
        master.shutdown()
        ours.close()
        theirs.close()
    lines = received.split(b"\r")[:4]
    for clock in lines[:3]:
        assert clock[:1] == b"z" and len(clock) == 9
        assert (int(clock[1:], 16) - stamp_us(before)) % 2**32 < 5_000_000  # the wall clock, as msg.timestamp
    assert lines[3][:7] == b"t080107" and len(lines[3]) == 15, lines[3]
    assert (int(lines[3][7:], 16) - stamp_us(before)) % 2**32 < 5_000_000  # the virtual bus's reception time
    assert bridge.counts.clock_lines == 3 and bridge.counts.to_emulator == 1 and not bridge.failures
