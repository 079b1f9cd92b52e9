"""The emulator bridge's SLCAN lines (orac/slcan_bridge.py), against the image's format (slcan.c)."""

from __future__ import annotations

import can
import pytest

from orac.slcan_bridge import Taken, format_frame, parse_line, window_from_env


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
