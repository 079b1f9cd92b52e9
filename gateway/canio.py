"""The gateway's receive path, with kernel drop counting.

python-can does not report frames the kernel dropped because a socket's
receive queue was full, and Python's ``socket`` module lacks the
``SO_RXQ_OVFL`` constant. On SocketCAN this reader opens its own raw socket
with ``SO_RXQ_OVFL`` (Linux value 40) and ``SO_TIMESTAMP``, so every frame
comes with its kernel timestamp and the kernel's running drop counter.
Other python-can interfaces (USB adapters without a kernel driver) fall
back to ``bus.recv`` with drop counting reported as unavailable.
"""

from __future__ import annotations

import select
import socket
import struct

import can

SO_RXQ_OVFL = 40  # include/uapi/asm-generic/socket.h
SO_TIMESTAMP = 29
SO_RCVBUFFORCE = 33
CAN_FRAME = struct.Struct("=IB3x8s")  # struct can_frame: can_id, len, pad, data
CAN_EFF_FLAG = 0x80000000
CAN_RTR_FLAG = 0x40000000
CAN_ERR_FLAG = 0x20000000
TIMEVAL = struct.Struct("@ll")
U32 = struct.Struct("@I")


class FrameSource:
    """Frames with kernel timestamps; ``kernel_drops`` is None where it cannot be known."""

    kernel_drops: int | None = None

    def recv(self, timeout_s: float) -> can.Message | None:
        raise NotImplementedError

    def close(self) -> None:
        pass


class SocketCanSource(FrameSource):
    def __init__(self, channel: str, rcvbuf_bytes: int = 8 << 20) -> None:
        self._sock = socket.socket(socket.PF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        try:  # as root, past net.core.rmem_max: a queue of thousands of frames while SDO holds the loop
            self._sock.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, rcvbuf_bytes)
        except PermissionError:
            self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf_bytes)
        self._sock.setsockopt(socket.SOL_SOCKET, SO_RXQ_OVFL, 1)
        self._sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
        self._sock.bind((channel,))
        self.channel = channel
        self.kernel_drops = 0
        self._anc = socket.CMSG_SPACE(TIMEVAL.size) + socket.CMSG_SPACE(U32.size)

    def recv(self, timeout_s: float) -> can.Message | None:
        ready, _, _ = select.select([self._sock], [], [], timeout_s)
        if not ready:
            return None
        data, ancdata, _flags, _addr = self._sock.recvmsg(CAN_FRAME.size, self._anc)
        timestamp = 0.0
        for level, kind, payload in ancdata:
            if level != socket.SOL_SOCKET:
                continue
            if kind == SO_TIMESTAMP and len(payload) >= TIMEVAL.size:
                sec, usec = TIMEVAL.unpack_from(payload)
                timestamp = sec + usec * 1e-6
            elif kind == SO_RXQ_OVFL and len(payload) >= U32.size:
                # a running count of frames the kernel dropped for this socket
                self.kernel_drops = U32.unpack_from(payload)[0]
        can_id, length, payload = CAN_FRAME.unpack(data)
        return can.Message(
            timestamp=timestamp,
            arbitration_id=can_id & (0x1FFFFFFF if can_id & CAN_EFF_FLAG else 0x7FF),
            is_extended_id=bool(can_id & CAN_EFF_FLAG),
            is_remote_frame=bool(can_id & CAN_RTR_FLAG),
            is_error_frame=bool(can_id & CAN_ERR_FLAG),
            dlc=length,
            data=payload[: min(length, 8)],
            channel=self.channel,
        )

    def close(self) -> None:
        self._sock.close()


class BusSource(FrameSource):
    """Any python-can bus: no kernel drop count."""

    def __init__(self, bus: can.BusABC) -> None:
        self._bus = bus

    def recv(self, timeout_s: float) -> can.Message | None:
        return self._bus.recv(timeout=timeout_s)


SOL_CAN_RAW = 101  # SOL_CAN_BASE + CAN_RAW
CAN_RAW_FILTER = 1
# What python-canopen's Network needs to read: SDO responses (0x581-0x5FF) and nothing else. The sample
# path reads every frame on its own socket; a second unfiltered reader (canopen's Notifier thread) doubled
# the per-frame work and, on one CPU, left the gateway behind the bus (DESIGN §4, "one reader per frame").
SDO_RESPONSE_FILTER = [{"can_id": 0x580, "can_mask": 0x780, "extended": False}]


def reject_all(bus: can.BusABC) -> None:
    """Give a send-only SocketCAN bus an empty kernel filter: its socket queues no frame at all."""
    sock = getattr(bus, "socket", None)
    if isinstance(sock, socket.socket):
        sock.setsockopt(SOL_CAN_RAW, CAN_RAW_FILTER, b"")


def open_source(interface: str, channel: str) -> tuple[FrameSource, can.BusABC]:
    """The receive path and a python-can bus for sending (SYNC through the broadcast manager).

    On SocketCAN the two are separate sockets and the sending one receives nothing (one reader per
    frame); elsewhere the one bus does both."""
    bus = can.Bus(interface=interface, channel=channel)
    if interface == "socketcan":
        reject_all(bus)
        return SocketCanSource(channel), bus
    return BusSource(bus), bus
