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

from orac.gateway.assembler import Assembler, ExpectedNode, NodeSample, Record
from orac.gateway.canio import FrameBatch
from orac.gateway.sync import SYNC_COB_ID, SyncCounter
from orac.protocol.tables import PdoLayout


def _names(names: list[str], most: int = 6) -> str:
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most else "")


# Several buses: a PDO at most this many SYNCs ahead of the newest SYNC read belongs to a SYNC of another bus
# not read yet (a few batches of one bus read before the other's); further ahead it is an orphan.
AHEAD_MAX = 20
# Several buses: a bus from which nothing (not even its SYNC echo) was read for this long of the other buses'
# time is silent. Longer than a heartbeat timeout: one bus's socket can be read up to a second or so behind
# the other's while the gateway catches up (measured: a 4x in User-Mode Linux, 0.3-0.4 s).
BUS_SILENCE_S = 2.0


@dataclass
class SyncOffset:
    """One bus's SYNC echo against the first channel's (the reference bus), over the session: the kernel time
    stamp of the same SYNC on this bus minus on the reference, in microseconds. Kept as running figures (flat
    cost per SYNC, nothing that grows with the session)."""

    syncs: int = 0  # SYNCs both buses brought
    last_us: float = 0.0
    worst_us: float = 0.0  # largest magnitude, its sign kept
    total_us: float = 0.0

    def observe(self, offset_us: float) -> None:
        self.syncs += 1
        self.last_us = offset_us
        self.total_us += offset_us
        if abs(offset_us) > abs(self.worst_us):
            self.worst_us = offset_us

    def report(self) -> dict[str, Any]:
        mean = self.total_us / self.syncs if self.syncs else None
        return {"sync_offset_syncs": self.syncs, "sync_offset_us_last": round(self.last_us, 1) if self.syncs else None,
                "sync_offset_us_mean": None if mean is None else round(mean, 1),
                "sync_offset_us_worst": round(self.worst_us, 1) if self.syncs else None}  # fmt: skip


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
    wrong_bus: int = 0  # frames of a node heard on another bus than the configuration puts it on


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
    # node name -> the channel (CAN interface) of the bus it rides, for a boat on two buses (docs/bus.md);
    # None (or one channel): one bus, every frame alike whatever its channel
    buses: dict[str, str] | None = None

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
        self.frames_by_channel: dict[str, int] = {}
        # per channel: (kernel time, frames so far) at its first and its latest SYNC: the bus's frame rate
        # while SYNC runs (boot-up, configuration and the wait after the last SYNC left out)
        self._sync_span: dict[str, tuple[float, int, float, int]] = {}
        # several buses: a SYNC counter per bus (each bus's PDOs follow its own SYNCs), one sequence for all
        channels = list(dict.fromkeys((self.buses or {}).values()))
        self._multi = len(channels) > 1
        self.channels = channels
        self.sync_offsets: dict[str, SyncOffset] = {}  # several buses: see below
        if self._multi:
            assert self.buses is not None
            missing = [n.name for n in self.nodes if n.name not in self.buses]
            if missing:
                raise ValueError(f"no bus given for {', '.join(missing)}")
            self._bus_sync = {ch: SyncCounter() for ch in channels}
            self._fast_by = {ch: {cob: v for cob, v in self._fast.items() if self.buses[v[0]] == ch}
                             for ch in channels}  # fmt: skip
            self._nodes_on = {ch: [n.name for n in self.nodes if self.buses[n.name] == ch] for ch in channels}
            self._last_frame_t = dict.fromkeys(channels, 0.0)
            self.bus_silent: dict[str, str] = dict.fromkeys(channels, "")  # why a bus is silent ("" = heard)
            self._wrong_bus_named: set[str] = set()
            # every other bus's SYNC echo against the first channel's (records carry each bus's time stamp)
            self.sync_offsets = {ch: SyncOffset() for ch in channels[1:]}

    @property
    def sequence(self) -> int:
        return self._sync.sequence

    def _sync_seen_on(self, channel: str, t: float) -> None:
        n = self.frames_by_channel.get(channel, 0)
        span = self._sync_span.get(channel)
        self._sync_span[channel] = (t, n, t, n) if span is None else (span[0], span[1], t, n)

    def frames_per_s_during_sync(self, channel: str) -> float | None:
        """Frames per second of kernel time on ``channel`` from its first SYNC to its latest."""
        span = self._sync_span.get(channel)
        if span is None or span[2] <= span[0]:
            return None
        return (span[3] - span[1]) / (span[2] - span[0])

    def bus_report(self) -> dict[str, dict[str, Any]]:
        """Per channel: frames received (all, and per second while SYNC ran), the SYNCs it missed, its nodes,
        and why it is silent (if it is)."""
        def rate(ch: str) -> float | None:
            r = self.frames_per_s_during_sync(ch)
            return None if r is None else round(r, 1)

        if not self._multi:
            return {ch: {"frames": n, "nodes": len(self.nodes), "frames_per_s_during_sync": rate(ch)}
                    for ch, n in self.frames_by_channel.items()}  # fmt: skip
        # each bus's SYNC echo against the first channel's (the reference: its own figures are None)
        offsets = {ch: (self.sync_offsets[ch].report() if ch in self.sync_offsets else
                        {**SyncOffset().report(), "sync_offset_reference": True}) for ch in self.channels}  # fmt: skip
        return {ch: {"frames": self.frames_by_channel.get(ch, 0), "nodes": len(self._nodes_on[ch]),
                     "frames_per_s_during_sync": rate(ch), "sync_gaps": self._bus_sync[ch].gaps,
                     "syncs_missed": self._bus_sync[ch].missed, "silent": self.bus_silent[ch], **offsets[ch]}
                for ch in self.channels}  # fmt: skip

    def _bus_sync_time(self, rec: Record, channel: str, t: float) -> None:
        """Note this bus's SYNC echo time in its record; once the reference bus's and another's are both there,
        that bus's offset from the reference (each pair once: when the later of the two arrives)."""
        times = rec.bus_sync_s
        if times is None:
            times = rec.bus_sync_s = {}
        times[channel] = t
        ref_ch = self.channels[0]
        ref = times.get(ref_ch)
        if ref is None:
            return
        # the reference bus came last: every other bus already there; else this bus alone
        for ch in [c for c in times if c != ref_ch] if channel == ref_ch else [channel]:
            self.sync_offsets[ch].observe((times[ch] - ref) * 1e6)

    def _heard(self, channel: str, t: float) -> None:
        self._last_frame_t[channel] = t
        if self.bus_silent[channel] == "frames":
            self.bus_silent[channel] = ""
            self._event(t, "bus_back", "", f"{channel}: frames again")

    @property
    def open_records(self) -> int:
        """SYNCs still waiting for a PDO of some node (emitted when complete or ``late_after`` SYNCs later)."""
        return len(self._assembler.open_records)

    def _event(self, t: float, kind: str, node: str, detail: str) -> None:
        self.events.append(Event(t, kind, node, detail))

    def feed(self, msg: can.Message) -> list[Record]:
        """Process one frame; return the records it completed (or made overdue)."""
        cob = msg.arbitration_id
        channel = msg.channel if isinstance(msg.channel, str) else ""
        self.frames_by_channel[channel] = self.frames_by_channel.get(channel, 0) + 1
        if self._multi:
            if channel not in self._bus_sync:
                self.counters.unexpected_frames += 1  # a bus this boat has not
                return []
            self._heard(channel, msg.timestamp)
        if msg.is_error_frame or msg.is_extended_id or msg.is_remote_frame:
            self.counters.unexpected_frames += 1
            return []
        if cob == SYNC_COB_ID:
            self._sync_seen_on(channel, msg.timestamp)
            return self._on_sync_bus(msg, channel) if self._multi else self._on_sync(msg)
        hit = self._by_cob.get(cob)
        if hit is not None:
            return self._pdo(hit, bytes(msg.data), msg.timestamp, channel)
        return self._other(msg)

    def feed_batch(self, batch: FrameBatch) -> list[Record]:
        """Process a batch of frames in order (the live receive path); the records they completed.

        The same as ``feed`` frame by frame, with the common case (a well-formed TPDO of an open SYNC)
        inlined: this loop runs for every frame on the bus."""
        out: list[Record] = []
        if not len(batch):
            return out
        fast = self._fast
        sync = self._sync
        if self._multi:
            bus_sync = self._bus_sync.get(batch.channel)
            if bus_sync is None:
                self.counters.unexpected_frames += len(batch)  # a bus this boat has not
                return out
            fast = self._fast_by[batch.channel]  # this bus's nodes: another's PDO takes the full path
            self._heard(batch.channel, batch.t[-1])
        self.frames_by_channel[batch.channel] = self.frames_by_channel.get(batch.channel, 0) + len(batch)
        opened = self._assembler.open_records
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
                    out += self._pdo(pair, data, batch.t[i], batch.channel)  # the full path says what is wrong
                    continue
                seq = sync.sequence - (sync.last_counter - c) % overflow
                rec = opened.get(seq)
                if rec is None and self._multi:
                    out += self._pdo(pair, data, batch.t[i], batch.channel)  # its SYNC may not be read yet
                    continue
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
                out += self._feed_counted(batch.message(i))  # SYNC, heartbeat, EMCY, the rest: the full path
        return out

    def _feed_counted(self, msg: can.Message) -> list[Record]:
        """``feed`` for a frame of a batch already counted (and heard) by ``feed_batch``."""
        channel = msg.channel if isinstance(msg.channel, str) else ""
        self.frames_by_channel[channel] -= 1
        return self.feed(msg)

    def _wrong_bus(self, node: str, channel: str, t: float, what: str) -> None:
        self.counters.wrong_bus += 1
        if node not in self._wrong_bus_named:  # named once per node; the counter keeps counting
            self._wrong_bus_named.add(node)
            assert self.buses is not None
            self._event(t, "wrong_bus", node, f"{what} on {channel}, but the configuration puts it on "
                        f"{self.buses[node]}: move its cable to that bus, or give it bus = \"{channel}\" in its "
                        f"[[nodes]] entry")  # fmt: skip

    def _pdo(self, hit: tuple[ExpectedNode, PdoLayout], data: bytes, t: float, channel: str = "") -> list[Record]:
        node, pdo = hit
        sync = self._sync
        if self._multi and self.buses is not None and self.buses[node.name] != channel:
            self._wrong_bus(node.name, channel, t, f"TPDO{pdo.number}")
        if len(data) != pdo.length:
            self.health[node.name].bad_pdos += 1
            self._event(t, "bad_pdo", node.name, f"TPDO{pdo.number} of {len(data)} bytes, expected {pdo.length}")
            return []
        counter = data[0]  # every TPDO starts with its SYNC's counter (src/orac/protocol/nodes/*.toml)
        if not 1 <= counter <= sync.overflow or sync.sequence == 0:
            self._assembler.orphans += 1
            self.counters.orphan_pdos = self._assembler.orphans
            return []
        done_early: list[Record] = []
        ahead = (counter - sync.last_counter) % sync.overflow
        if self._multi and 0 < ahead <= AHEAD_MAX:
            # several buses: a bus read ahead of the others, whose own SYNC echo was missed, brings a PDO of
            # a SYNC no bus has brought yet: its record (and any before it) open now as placeholders
            done_early = self._open_ahead(sync.sequence + ahead, counter, t)
        done = self._assembler.add(sync.sequence_of(counter), node, pdo, data)
        if done_early:
            return self._count(done_early + ([done] if done is not None else []))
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
        self._check_heartbeats(msg.timestamp)
        return self._count(done + self._assembler.open(seq, counter, msg.timestamp))

    def _check_heartbeats(self, t: float, names: list[str] | None = None) -> None:
        for name, h in (self.health.items() if names is None else ((n, self.health[n]) for n in names)):
            silent_s = t - h.last_heartbeat_s
            if not h.heartbeat_lost and h.last_heartbeat_s and silent_s > self.heartbeat_timeout_s:
                h.heartbeat_lost = True
                h.heartbeat_losses += 1
                self._event(t, "heartbeat_lost", name, f"no heartbeat for {t - h.last_heartbeat_s:.2f} s")

    def _on_sync_bus(self, msg: can.Message, channel: str) -> list[Record]:
        """A SYNC on one of several buses. Every bus carries the same counter for the same SYNC (one SYNC
        counter, src/orac/gateway/sync.py SyncGroup): the SYNC's sequence is the one nearest the newest opened that
        carries this counter, so a bus read a little behind the other (or back after a silence) lands on the
        right records. The first bus to bring a SYNC opens its record; a SYNC no bus brought is a placeholder
        until one does. Gaps are counted per bus (a bus's own SYNC echo missing). ``self._sync`` follows the
        newest SYNC of any bus, and places every bus's PDOs: a PDO's SYNC is the newest one with its counter,
        whichever bus brought it (so a bus whose own SYNC echo was missed still fills its records)."""
        if len(msg.data) != 1 or not 1 <= msg.data[0] <= self._sync.overflow:
            self.counters.bad_syncs += 1
            return []
        counter = msg.data[0]
        bus = self._bus_sync[channel]
        overflow = bus.overflow
        newest = self._sync
        if newest.sequence == 0:
            seq = counter  # the first SYNC of a session carries counter 1
        else:
            back = (newest.last_counter - counter) % overflow
            seq = newest.sequence - back if back < overflow // 2 else newest.sequence + overflow - back
        if seq <= bus.sequence:
            self.counters.bad_syncs += 1  # a SYNC this bus already brought, out of order
            return []
        missed = seq - bus.sequence - 1
        if missed:
            bus.gaps += 1
            bus.missed += missed
            self._event(msg.timestamp, "sync_gap", "", f"{missed} SYNC(s) missing on {channel} before sequence {seq}")
        bus.sequence, bus.last_counter = seq, counter
        # a bus's nodes are supervised by its own SYNCs' times: the buses are read one after the other, so
        # one may be processed a little behind the other, and its heartbeats must not look late for that
        self._check_heartbeats(msg.timestamp, self._nodes_on[channel])
        self.counters.sync_gaps = sum(b.gaps for b in self._bus_sync.values())
        self.counters.syncs_missed = sum(b.missed for b in self._bus_sync.values())
        if seq <= newest.sequence:  # another bus opened it: this bus's SYNC of a placeholder makes it seen
            rec = self._assembler.open_records.get(seq)
            if rec is not None:
                if not rec.sync_seen:
                    rec.sync_seen, rec.sync_time_s = True, msg.timestamp
                    self.counters.placeholder_records -= 1
                self._bus_sync_time(rec, channel, msg.timestamp)
            return []
        done: list[Record] = []
        ahead = seq - newest.sequence - 1  # SYNCs no bus has brought yet
        prev = self._last_sync_t or msg.timestamp
        for k in range(ahead, 0, -1):
            t = prev + (msg.timestamp - prev) * (ahead + 1 - k) / (ahead + 1)
            done += self._assembler.open(seq - k, (counter - k - 1) % overflow + 1, t, seen=False)
        self.counters.placeholder_records += ahead
        newest.sequence, newest.last_counter, self._last_sync_t = seq, counter, msg.timestamp
        self.counters.syncs = seq
        self._check_buses(msg.timestamp)
        done += self._assembler.open(seq, counter, msg.timestamp)
        rec = self._assembler.open_records.get(seq)
        if rec is not None:
            self._bus_sync_time(rec, channel, msg.timestamp)
        return self._count(done)

    def _open_ahead(self, seq: int, counter: int, t: float) -> list[Record]:
        newest = self._sync
        ahead = seq - newest.sequence
        prev = self._last_sync_t or t
        done: list[Record] = []
        for k in range(ahead - 1, -1, -1):
            tk = prev + (t - prev) * (ahead - k) / ahead
            done += self._assembler.open(seq - k, (counter - k - 1) % newest.overflow + 1, tk, seen=False)
        self.counters.placeholder_records += ahead
        newest.sequence, newest.last_counter, self._last_sync_t = seq, counter, t
        self.counters.syncs = seq
        return done

    def _check_buses(self, t: float) -> None:
        """A bus that brings nothing (not even its SYNC echo), or whose every node lost its heartbeat, is named
        once, with what to check; ``bus_back`` when it is heard again."""
        for ch in self.channels:
            if self.bus_silent[ch]:
                continue
            last = self._last_frame_t[ch]
            names = self._nodes_on[ch]
            if last and t - last > BUS_SILENCE_S:
                self.bus_silent[ch] = "frames"
                self._check_heartbeats(t, names)
                self._event(t, "bus_silent", "", f"{ch}: no frame for {t - last:.2f} s, not even its SYNC: its "
                            f"{len(names)} nodes ({_names(names)}) go unheard; check the interface, the bus "
                            f"cable and its termination")  # fmt: skip
            elif names and all(self.health[n].heartbeat_lost for n in names):
                self.bus_silent[ch] = "nodes"
                self._event(t, "bus_silent", "", f"{ch}: every node on it lost its heartbeat ({_names(names)}) "
                            f"while its SYNC still arrives: the bus's nodes are unpowered or cut off")  # fmt: skip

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
        if self._multi and self.buses is not None and self.buses[node.name] != msg.channel:
            self._wrong_bus(node.name, str(msg.channel), msg.timestamp, "heartbeat")
        if h.heartbeat_lost:
            h.heartbeat_lost = False
            self._event(msg.timestamp, "heartbeat_back", node.name,
                        f"after {msg.timestamp - h.last_heartbeat_s:.2f} s")
            if self._multi and self.buses is not None:
                ch = self.buses[node.name]
                if self.bus_silent[ch] == "nodes":
                    self.bus_silent[ch] = ""
                    self._event(msg.timestamp, "bus_back", "", f"{ch}: {node.name} answers again")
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
