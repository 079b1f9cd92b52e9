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

import ctypes
import ctypes.util
import select
import socket
import struct
from dataclasses import dataclass

import can
import numpy as np

SO_RXQ_OVFL = 40  # include/uapi/asm-generic/socket.h
SO_TIMESTAMP = 29
SO_RCVBUFFORCE = 33
CAN_FRAME = struct.Struct("=IB3x8s")  # struct can_frame: can_id, len, pad, data
CAN_EFF_FLAG = 0x80000000
CAN_RTR_FLAG = 0x40000000
CAN_ERR_FLAG = 0x20000000
TIMEVAL = struct.Struct("@ll")
U32 = struct.Struct("@I")


# struct can_frame as numpy sees a batch of them: can_id (with the EFF/RTR/ERR flags), len, pad, data
CAN_FRAME_DTYPE = np.dtype([("can_id", "<u4"), ("len", "u1"), ("pad", "u1", (3,)), ("data", "u1", (8,))])
SPECIAL_FLAGS = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG


@dataclass
class FrameBatch:
    """Frames received together, in bus order: numpy columns for the raw log, Python lists for the pipeline.

    ``can_id`` keeps the kernel's flag bits (EFF/RTR/ERR); ``cob`` is the identifier without them and
    ``special`` is non-zero for a frame that is not a standard data frame."""

    sec: np.ndarray  # int64, kernel time, whole seconds
    usec: np.ndarray  # int64, microseconds
    can_id: np.ndarray  # uint32
    dlc: np.ndarray  # uint8
    payload: np.ndarray  # (n, 8) uint8
    channel: str = "can0"

    def __post_init__(self) -> None:
        self.t: list[float] = (self.sec + self.usec * 1e-6).tolist()
        ids = self.can_id
        self.special: list[int] = (ids & SPECIAL_FLAGS).tolist()
        eff = (ids & CAN_EFF_FLAG) != 0
        self.cob: list[int] = np.where(eff, ids & 0x1FFFFFFF, ids & 0x7FF).tolist()
        raw = self.payload.tobytes()
        self.data: list[bytes] = [raw[8 * i:8 * i + min(n, 8)] for i, n in enumerate(self.dlc.tolist())]

    def __len__(self) -> int:
        return len(self.t)

    def message(self, i: int) -> can.Message:
        flags = self.special[i]
        return can.Message(timestamp=self.t[i], arbitration_id=self.cob[i], is_extended_id=bool(flags & CAN_EFF_FLAG),
                           is_remote_frame=bool(flags & CAN_RTR_FLAG), is_error_frame=bool(flags & CAN_ERR_FLAG),
                           dlc=int(self.dlc[i]), data=self.data[i], channel=self.channel)

    @classmethod
    def of(cls, messages: list[can.Message]) -> FrameBatch:
        """A batch from python-can messages (other interfaces, replay, tests)."""
        n = len(messages)
        us = np.array([round(m.timestamp * 1e6) for m in messages], dtype=np.int64)
        ids = np.array([(m.arbitration_id | (CAN_EFF_FLAG if m.is_extended_id else 0)
                         | (CAN_RTR_FLAG if m.is_remote_frame else 0) | (CAN_ERR_FLAG if m.is_error_frame else 0))
                        for m in messages], dtype=np.uint32)  # fmt: skip
        payload = np.zeros((n, 8), dtype=np.uint8)
        for i, m in enumerate(messages):
            payload[i, :len(m.data)] = np.frombuffer(bytes(m.data[:8]), dtype=np.uint8)
        dlc = np.array([min(len(m.data), 8) if not m.is_remote_frame else m.dlc for m in messages], dtype=np.uint8)
        channel = messages[0].channel if n and isinstance(messages[0].channel, str) else "can0"
        return cls(us // 1_000_000, us % 1_000_000, ids, dlc, payload, channel)


class FrameSource:
    """Frames with kernel timestamps; ``kernel_drops`` is None where it cannot be known."""

    kernel_drops: int | None = None

    def recv(self, timeout_s: float) -> can.Message | None:
        raise NotImplementedError

    def recv_batch(self, timeout_s: float, max_frames: int = 256) -> FrameBatch | None:
        """Every frame waiting (up to ``max_frames``), after waiting up to ``timeout_s`` for the first."""
        first = self.recv(timeout_s)
        if first is None:
            return None
        out = [first]
        while len(out) < max_frames and (msg := self.recv(0.0)) is not None:
            out.append(msg)
        return FrameBatch.of(out)

    def recv_batches(self, timeout_s: float, max_frames: int = 256) -> list[FrameBatch]:
        """The frames waiting, one batch per bus that has any (one bus: at most one batch)."""
        batch = self.recv_batch(timeout_s, max_frames)
        return [] if batch is None else [batch]

    def close(self) -> None:
        pass


class _IoVec(ctypes.Structure):
    _fields_ = [("iov_base", ctypes.c_void_p), ("iov_len", ctypes.c_size_t)]


class _MsgHdr(ctypes.Structure):
    _fields_ = [("msg_name", ctypes.c_void_p), ("msg_namelen", ctypes.c_uint32), ("msg_iov", ctypes.c_void_p),
                ("msg_iovlen", ctypes.c_size_t), ("msg_control", ctypes.c_void_p),
                ("msg_controllen", ctypes.c_size_t), ("msg_flags", ctypes.c_int)]


class _MMsgHdr(ctypes.Structure):
    _fields_ = [("msg_hdr", _MsgHdr), ("msg_len", ctypes.c_uint)]


_libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
_recvmmsg = _libc.recvmmsg
_recvmmsg.argtypes = [ctypes.c_int, ctypes.POINTER(_MMsgHdr), ctypes.c_uint, ctypes.c_int, ctypes.c_void_p]
_recvmmsg.restype = ctypes.c_int
MSG_DONTWAIT = 0x40
CONTROL_BYTES = 64  # CMSG_SPACE(timeval) + CMSG_SPACE(u32) = 32 + 24
CMSGHDR = struct.Struct("@NiI")  # cmsg_len, cmsg_level, cmsg_type


class _BatchBuffers:
    """recvmmsg's vectors: ``n`` frames and their control messages, allocated once and reused."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.frames = (ctypes.c_char * (16 * n))()
        self.control = (ctypes.c_char * (CONTROL_BYTES * n))()
        self.iov = (_IoVec * n)()
        self.hdrs = (_MMsgHdr * n)()
        base_f = ctypes.addressof(self.frames)
        base_c = ctypes.addressof(self.control)
        for i in range(n):
            self.iov[i].iov_base = base_f + 16 * i
            self.iov[i].iov_len = 16
            h = self.hdrs[i].msg_hdr
            h.msg_iov = ctypes.addressof(self.iov[i])
            h.msg_iovlen = 1
            h.msg_control = base_c + CONTROL_BYTES * i
        self.frame_view = np.frombuffer(memoryview(self.frames).cast("B"), dtype=CAN_FRAME_DTYPE)
        self.control_view = np.frombuffer(memoryview(self.control).cast("B"), dtype=np.uint8).reshape(n, CONTROL_BYTES)

    def rearm(self, count: int) -> None:
        for i in range(count):
            self.hdrs[i].msg_hdr.msg_controllen = CONTROL_BYTES
            self.hdrs[i].msg_hdr.msg_flags = 0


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
        self._buffers: _BatchBuffers | None = None

    def recv_batch(self, timeout_s: float, max_frames: int = 256) -> FrameBatch | None:
        """Up to ``max_frames`` frames in one system call (recvmmsg), each with its kernel timestamp;
        the kernel's drop counter from the last control message that carries one."""
        ready, _, _ = select.select([self._sock], [], [], timeout_s)
        if not ready:
            return None
        buf = self._buffers
        if buf is None or buf.n < max_frames:
            buf = self._buffers = _BatchBuffers(max_frames)
        buf.rearm(max_frames)
        count = _recvmmsg(self._sock.fileno(), buf.hdrs, max_frames, MSG_DONTWAIT, None)
        if count < 0:
            err = ctypes.get_errno()
            if err in (11,):  # EAGAIN: taken by nobody else, but be safe
                return None
            raise OSError(err, f"recvmmsg on {self.channel} failed")
        if count == 0:
            return None
        frames = buf.frame_view[:count].copy()
        control = buf.control_view[:count]
        sec, usec = self._timestamps(control, count)
        self._drops(buf, control, count)
        return FrameBatch(sec, usec, frames["can_id"], frames["len"], frames["data"], self.channel)

    @staticmethod
    def _timestamps(control: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
        # the kernel puts SO_TIMESTAMP first: cmsghdr (16 bytes) then struct timeval (two longs)
        level = control[:, 8:12].copy().view("<i4")[:, 0]
        kind = control[:, 12:16].copy().view("<i4")[:, 0]
        tv = control[:, 16:32].copy().view("<i8")
        ok = (level == socket.SOL_SOCKET) & (kind == SO_TIMESTAMP)
        sec = np.where(ok, tv[:, 0], 0).astype(np.int64)
        usec = np.where(ok, tv[:, 1], 0).astype(np.int64)
        return sec, usec

    def _drops(self, buf: _BatchBuffers, control: np.ndarray, count: int) -> None:
        # SO_RXQ_OVFL comes second, and only once the socket has dropped something
        for i in range(count - 1, -1, -1):
            if buf.hdrs[i].msg_hdr.msg_controllen > 32:
                level, kind = struct.unpack_from("@iI", bytes(control[i, 40:48]))
                if level == socket.SOL_SOCKET and kind == SO_RXQ_OVFL:
                    self.kernel_drops = int(struct.unpack_from("@I", bytes(control[i, 48:52]))[0])
                return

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


class MultiSource(FrameSource):
    """Several buses read by one thread (the caller's): ``select`` over their raw sockets, then every ready
    socket's waiting frames, each bus's batch carrying its channel. One reader per frame, no thread of its
    own that could die unseen; a bus that floods cannot starve another (every ready bus is read each call).
    ``kernel_drops`` is the sum over the buses, ``drops_by_channel`` each bus's."""

    def __init__(self, sources: list[SocketCanSource]) -> None:
        if not sources:
            raise ValueError("no bus to read")
        self.sources = sources
        self.kernel_drops = 0
        self._next = 0

    @property
    def drops_by_channel(self) -> dict[str, int | None]:
        return {s.channel: s.kernel_drops for s in self.sources}

    def _ready(self, timeout_s: float) -> list[SocketCanSource]:
        ready, _, _ = select.select([s._sock for s in self.sources], [], [], timeout_s)
        return [s for s in self.sources if s._sock in ready]

    def _count(self) -> None:
        self.kernel_drops = sum(s.kernel_drops or 0 for s in self.sources)

    def recv(self, timeout_s: float) -> can.Message | None:
        ready = self._ready(timeout_s)
        if not ready:
            return None
        # take turns, so a busy bus does not hide the other one's frames while the loop reads one at a time
        self._next = (self._next + 1) % len(ready)
        msg = ready[self._next].recv(0.0)
        self._count()
        return msg

    def recv_batch(self, timeout_s: float, max_frames: int = 256) -> FrameBatch | None:
        batches = self.recv_batches(timeout_s, max_frames)
        return batches[0] if batches else None  # the others' frames stay queued in their sockets

    def recv_batches(self, timeout_s: float, max_frames: int = 256) -> list[FrameBatch]:
        out = []
        for source in self._ready(timeout_s):
            batch = source.recv_batch(0.0, max_frames)
            if batch is not None:
                out.append(batch)
        self._count()
        return out

    def close(self) -> None:
        for s in self.sources:
            s.close()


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


def open_sources(interface: str, channels: tuple[str, ...] | list[str]) -> tuple[FrameSource, list[can.BusABC]]:
    """Every bus of the boat: one receive path over all of them (one reader per frame) and a send-only
    python-can bus per channel (SYNC through each bus's broadcast manager), in the order of ``channels``."""
    if len(channels) == 1:
        source, bus = open_source(interface, channels[0])
        return source, [bus]
    if interface != "socketcan":
        raise ValueError(f"two buses need SocketCAN (one reader over both raw sockets); {interface!r} is not")
    buses: list[can.BusABC] = []
    sources: list[SocketCanSource] = []
    try:
        for channel in channels:
            bus = can.Bus(interface=interface, channel=channel)
            buses.append(bus)
            reject_all(bus)
            sources.append(SocketCanSource(channel))
    except BaseException:
        for b in buses:
            b.shutdown()
        for s in sources:
            s.close()
        raise
    return MultiSource(sources), buses
