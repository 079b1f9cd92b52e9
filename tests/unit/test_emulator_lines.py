"""The serial lines that carry a host QEMU's USART into User-Mode Linux (src/orac/sandbox/emulator_lines.py): framing,
the end report, and a request the host refuses. The whole path (QEMU on the host, the bridge inside UML) runs in
tests/integration/test_firmware_qemu.py."""

from __future__ import annotations

import os
import socket

import pytest

from orac.sandbox import emulator_lines
from orac.sandbox.emulator_lines import END, START, HostLine, LineServer, _split_control


def test_split_at_the_first_control_byte() -> None:
    assert _split_control(b"t0001\r") == (b"t0001\r", b"", b"")
    assert _split_control(b"t0001\r\x04") == (b"t0001\r", END, b"")
    assert _split_control(b"ab\x01{...}\ncd\x04") == (b"ab", START, b"{...}\ncd\x04")


def test_host_line_returns_the_bytes_before_the_end_report_and_its_status() -> None:
    r, w = os.pipe()
    line = HostLine(r, head=b"t7050100\r")
    line.settimeout(1.0)
    try:
        assert line.recv(100) == b"t7050100\r"  # what came with the host's answer
        os.write(w, b"t1850\r\x04")
        assert line.recv(100) == b"t1850\r"
        assert line.poll() is None  # the status has not arrived yet
        os.write(w, b"3\n")
        assert line.recv(100) == b""
        assert line.poll() == 3
    finally:
        os.close(w)
        line.close()


def test_host_line_times_out_like_a_socket() -> None:
    r, w = os.pipe()
    line = HostLine(r)
    line.settimeout(0.01)
    try:
        with pytest.raises(TimeoutError):
            line.recv(10)
    finally:
        os.close(w)
        line.close()


def test_a_request_the_host_cannot_serve_is_answered_with_why() -> None:
    server = LineServer(count=1)
    guest = socket.socket(fileno=os.dup(server.pairs[0][1].fileno()))
    server.start()
    try:
        guest.settimeout(5.0)
        guest.sendall(b"stale bytes" + START + b'{"kind": "nope", "node_id": 5}\n')
        answer = b""
        while b"\n" not in answer:
            answer += guest.recv(100)
        assert answer.startswith(START + b"error: ") and b"nope" in answer, answer
    finally:
        guest.close()
        server.close()


def test_no_lines_when_qemu_is_kept_in_the_guest(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(emulator_lines.LINES_ENV, "/dev/ttyS1,/dev/ttyS2")
    assert emulator_lines.available() == ["/dev/ttyS1", "/dev/ttyS2"]
    monkeypatch.setenv(emulator_lines.IN_GUEST_ENV, "1")
    assert emulator_lines.available() == []
