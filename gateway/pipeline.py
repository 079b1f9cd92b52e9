"""From CAN frames to records: the gateway's processing, as a pure function of the frames.

The live gateway and offline re-processing of a recorded ``raw.log`` feed
the same frames, in the same order, with the same kernel timestamps, into
this class, so they produce the same records. Supervision (heartbeat, EMCY,
boot-ups, malformed PDOs, SYNC gaps) happens here too and is reported as
events, never hidden.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from typing import Any

import can
from canopen.emcy import EmcyError

from gateway.assembler import Assembler, ExpectedNode, NodeSample, Record
from gateway.canio import FrameBatch
from gateway.sync import SYNC_COB_ID, SyncCounter
from protocol.tables import PdoLayout

NMT_STATES = {0x00: "BOOTUP", 0x04: "STOPPED", 0x05: "OPERATIONAL", 0x7F: "PRE-OPERATIONAL"}


@dataclass
class Event:
    t: float
    kind: str  # boot, heartbeat_lost, heartbeat_back, emcy, bad_pdo, sync_gap, unexpected_frame
    node: str
    detail: str

    def as_dict(self) -> dict[str, Any]:
        return {"t": self.t, "kind": self.kind, "node": self.node, "detail": self.detail}


@dataclass
class NodeHealth:
    state: str = "UNKNOWN"
    last_heartbeat_s: float = 0.0
    boots: int = 0
    heartbeat_losses: int = 0
    heartbeat_lost: bool = False
    emcy: int = 0
    last_emcy: str = ""
    bad_pdos: int = 0


@dataclass
class Counters:
    syncs: int = 0
    sync_gaps: int = 0
    syncs_missed: int = 0
    records: int = 0
    records_complete: int = 0
    records_incomplete: int = 0
    orphan_pdos: int = 0
    unexpected_frames: int = 0
    bad_syncs: int = 0
    placeholder_records: int = 0  # records opened for SYNCs the gateway missed (counter gaps)


@dataclass
class Pipeline:
    nodes: list[ExpectedNode]
    heartbeat_timeout_s: float = 0.35  # 3.5 heartbeat periods at the configured 100 ms
    # SYNCs a record waits for a late PDO before it is emitted marked incomplete: 0.5 s at 100 Hz, well
    # inside the 240-count SYNC cycle, so a node that stalls briefly is late, not lost
    late_after: int = 50
    health: dict[str, NodeHealth] = field(default_factory=dict)
    counters: Counters = field(default_factory=Counters)
    events: list[Event] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._assembler = Assembler(self.nodes, late_after=self.late_after)
        self._sync = SyncCounter()
        self._by_id = {n.node_id: n for n in self.nodes}
        self._by_cob = self._assembler.by_cob
        # cob -> what feed_batch needs of a TPDO, looked up once per frame
        self._fast: dict[int, tuple[str, int, int, int, dict[int, PdoLayout], tuple[ExpectedNode, PdoLayout]]] = {}
        for n in self.nodes:
            layouts = {p.number: p for p in n.tables.tpdos}
            for p in n.tables.tpdos:
                if not p.struct_format.startswith("<B") or p.fields[0].key != "sync_counter":
                    raise ValueError(f"{n.name} TPDO{p.number} does not start with its SYNC counter")
                self._fast[p.cob_id(n.node_id)] = (n.name, p.number, p.length, n.every.get(p.number, 1), layouts,
                                                   (n, p))
        for n in self.nodes:
            self.health.setdefault(n.name, NodeHealth())
        self.booted: list[str] = []  # node names that sent a boot-up since last drained
        self._last_sync_t = 0.0

    @property
    def sequence(self) -> int:
        return self._sync.sequence

    @property
    def open_records(self) -> int:
        """SYNCs still waiting for a PDO of some node (emitted when complete or ``late_after`` SYNCs later)."""
        return len(self._assembler.open_records)

    def _event(self, t: float, kind: str, node: str, detail: str) -> None:
        self.events.append(Event(t, kind, node, detail))

    def feed(self, msg: can.Message) -> list[Record]:
        """Process one frame; return the records it completed (or made overdue)."""
        cob = msg.arbitration_id
        if msg.is_error_frame or msg.is_extended_id or msg.is_remote_frame:
            self.counters.unexpected_frames += 1
            return []
        if cob == SYNC_COB_ID:
            return self._on_sync(msg)
        hit = self._by_cob.get(cob)
        if hit is not None:
            return self._pdo(hit, bytes(msg.data), msg.timestamp)
        return self._other(msg)

    def feed_batch(self, batch: FrameBatch) -> list[Record]:
        """Process a batch of frames in order (the live receive path); the records they completed.

        The same as ``feed`` frame by frame, with the common case (a well-formed TPDO of an open SYNC)
        inlined: this loop runs for every frame on the bus."""
        out: list[Record] = []
        fast = self._fast
        opened = self._assembler.open_records
        sync = self._sync
        overflow = sync.overflow
        special = batch.special
        datas = batch.data
        for i, cob in enumerate(batch.cob):
            hit = fast.get(cob)
            if hit is not None and not special[i]:
                data = datas[i]
                name, number, length, every, layouts, pair = hit
                c = data[0] if data else 0
                if len(data) != length or not 1 <= c <= overflow or sync.sequence == 0:
                    out += self._pdo(pair, data, batch.t[i])  # the full path says what is wrong
                    continue
                seq = sync.sequence - (sync.last_counter - c) % overflow
                rec = opened.get(seq)
                if rec is None:
                    self._assembler.orphans += 1
                    self.counters.orphan_pdos = self._assembler.orphans
                    continue
                sample = rec.samples.get(name)
                if sample is None:
                    sample = rec.samples[name] = NodeSample(name, layouts=layouts)
                if number not in sample.raw:
                    sc = rec.sync_counter
                    if every == 1 or sc == 0 or (sc - 1) % every == 0:
                        rec.received += 1
                    sample.pdos_received.add(number)
                sample.raw[number] = data
                sample.values = None  # decoded again when read
                if rec.received >= rec.expected:
                    del opened[seq]
                    out += self._count([rec])
            elif special[i]:
                self.counters.unexpected_frames += 1
            elif cob == SYNC_COB_ID or not 0x581 <= cob <= 0x67F:
                out += self.feed(batch.message(i))  # SYNC, heartbeat, EMCY, the rest: rare, the full path
        return out

    def _pdo(self, hit: tuple[ExpectedNode, PdoLayout], data: bytes, t: float) -> list[Record]:
        node, pdo = hit
        if len(data) != pdo.length:
            self.health[node.name].bad_pdos += 1
            self._event(t, "bad_pdo", node.name, f"TPDO{pdo.number} of {len(data)} bytes, expected {pdo.length}")
            return []
        counter = data[0]  # every TPDO starts with its SYNC's counter (protocol/nodes/*.toml)
        if not 1 <= counter <= self._sync.overflow or self._sync.sequence == 0:
            self._assembler.orphans += 1
            self.counters.orphan_pdos = self._assembler.orphans
            return []
        done = self._assembler.add(self._sync.sequence_of(counter), node, pdo, data)
        return self._count([done]) if done is not None else []

    def _other(self, msg: can.Message) -> list[Record]:
        cob = msg.arbitration_id
        if 0x701 <= cob <= 0x77F:
            self._on_heartbeat(msg)
        elif 0x081 <= cob <= 0x0FF:
            self._on_emcy(msg)
        elif cob in (0x000, 0x100) or 0x581 <= cob <= 0x67F:
            pass  # NMT, TIME, SDO: the master's own conversation
        else:
            self.counters.unexpected_frames += 1
        return []

    def _on_sync(self, msg: can.Message) -> list[Record]:
        if len(msg.data) != 1 or not 1 <= msg.data[0] <= self._sync.overflow:
            self.counters.bad_syncs += 1
            return []
        counter = msg.data[0]
        seq, missed = self._sync.observe(counter)
        done: list[Record] = []
        if missed:
            self._event(msg.timestamp, "sync_gap", "", f"{missed} SYNC(s) missing before sequence {seq}")
            # every sequence number gets a record: the missed SYNCs' ones are marked, their time interpolated
            prev = self._last_sync_t or msg.timestamp
            for k in range(missed, 0, -1):
                t = prev + (msg.timestamp - prev) * (missed + 1 - k) / (missed + 1)
                c = (counter - k - 1) % self._sync.overflow + 1
                done += self._assembler.open(seq - k, c, t, seen=False)
            self.counters.placeholder_records += missed
        self._last_sync_t = msg.timestamp
        self.counters.syncs = seq
        self.counters.sync_gaps = self._sync.gaps
        self.counters.syncs_missed = self._sync.missed
        for name, h in self.health.items():
            silent_s = msg.timestamp - h.last_heartbeat_s
            if not h.heartbeat_lost and h.last_heartbeat_s and silent_s > self.heartbeat_timeout_s:
                h.heartbeat_lost = True
                h.heartbeat_losses += 1
                self._event(msg.timestamp, "heartbeat_lost", name,
                            f"no heartbeat for {msg.timestamp - h.last_heartbeat_s:.2f} s")
        return self._count(done + self._assembler.open(seq, counter, msg.timestamp))

    def _on_heartbeat(self, msg: can.Message) -> None:
        node = self._by_id.get(msg.arbitration_id - 0x700)
        if node is None:
            self.counters.unexpected_frames += 1
            return
        h = self.health[node.name]
        if len(msg.data) != 1:
            self._event(msg.timestamp, "bad_heartbeat", node.name, f"{len(msg.data)} bytes")
            return
        state = NMT_STATES.get(msg.data[0] & 0x7F, f"0x{msg.data[0]:02X}")
        if state == "BOOTUP":
            h.boots += 1
            self.booted.append(node.name)
            self._event(msg.timestamp, "boot", node.name, "boot-up")
        if h.heartbeat_lost:
            h.heartbeat_lost = False
            self._event(msg.timestamp, "heartbeat_back", node.name,
                        f"after {msg.timestamp - h.last_heartbeat_s:.2f} s")
        h.state = state
        h.last_heartbeat_s = msg.timestamp

    def _on_emcy(self, msg: can.Message) -> None:
        node = self._by_id.get(msg.arbitration_id - 0x80)
        if node is None:
            self.counters.unexpected_frames += 1
            return
        h = self.health[node.name]
        data = bytes(msg.data).ljust(8, b"\0")
        code, register = struct.unpack_from("<HB", data)
        err = EmcyError(code, register, data[3:8], msg.timestamp)
        h.emcy += 1
        text = f"0x{code:04X} {err.get_desc() or 'manufacturer specific'}; register 0x{register:02X}; " \
               f"data {data[3:8].hex()}"
        if code == 0:
            text = "error reset / no error"
        h.last_emcy = text
        self._event(msg.timestamp, "emcy", node.name, text)

    def _count(self, records: list[Record]) -> list[Record]:
        for r in records:
            self.counters.records += 1
            if r.complete:
                self.counters.records_complete += 1
            else:
                self.counters.records_incomplete += 1
        self.counters.orphan_pdos = self._assembler.orphans
        return records

    def finish(self) -> list[Record]:
        return self._count(self._assembler.flush())
