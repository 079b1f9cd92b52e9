"""One recording session: find the nodes, configure them, SYNC, assemble, record, publish.

The CANopen services (NMT, SDO) go through python-canopen on its own
socket; the gateway's sample path reads a second socket in this thread, so
no background thread sits between a frame and the record it belongs to.
"""

from __future__ import annotations

import struct
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import can
import canopen

from gateway.assembler import Assembler, ExpectedNode, Record
from gateway.config import GatewayConfig, NodeConfig
from gateway.publisher import SamplePublisher
from gateway.recorder import Recorder
from gateway.sync import SYNC_COB_ID, SyncCounter, SyncProducer
from protocol.generated import BY_KIND

EDS_DIR = Path(__file__).resolve().parent.parent / "protocol" / "eds"
NMT_STATES = {0x00: "BOOTUP", 0x04: "STOPPED", 0x05: "OPERATIONAL", 0x7F: "PRE-OPERATIONAL"}


class GatewayError(RuntimeError):
    """The session cannot run (a node missing, refusing its configuration ...)."""


@dataclass
class NodeHealth:
    state: str = "UNKNOWN"
    last_heartbeat_s: float = 0.0
    boots: int = 0
    heartbeat_losses: int = 0
    emcy: int = 0
    bad_pdos: int = 0


@dataclass
class SessionSummary:
    samples_expected: int = 0
    syncs_seen: int = 0
    sync_gaps: int = 0
    syncs_missed: int = 0
    records: int = 0
    records_complete: int = 0
    records_incomplete: int = 0
    orphan_pdos: int = 0
    published: int = 0
    recording: str = ""
    nodes: dict[str, dict[str, Any]] = field(default_factory=dict)


def _log(msg: str) -> None:
    print(f"gateway: {msg}", file=sys.stderr, flush=True)


class Gateway:
    def __init__(self, config: GatewayConfig, publisher: SamplePublisher | None = None) -> None:
        self.config = config
        self.publisher = publisher
        self.expected = [ExpectedNode(n.name, n.node_id, BY_KIND[n.kind]) for n in config.nodes]
        self.health = {n.name: NodeHealth() for n in config.nodes}
        self._by_id = {n.node_id: n for n in config.nodes}

    # --- CANopen services -------------------------------------------------------------------
    def _wait_present(self, bus: can.BusABC, recorder: Recorder) -> None:
        """Wait for boot-up or heartbeat of every node; refuse when a required one is absent."""
        deadline = time.monotonic() + self.config.boot_timeout_s
        waiting = {n.node_id for n in self.config.nodes}
        while waiting and time.monotonic() < deadline:
            msg = bus.recv(timeout=0.1)
            if msg is None:
                continue
            recorder.frame(msg)
            self._supervise(msg)
            if 0x701 <= msg.arbitration_id <= 0x77F:
                waiting.discard(msg.arbitration_id - 0x700)
        absent = [self._by_id[i] for i in sorted(waiting)]
        missing_required = [n.name for n in absent if n.required]
        if missing_required:
            raise GatewayError(
                f"required node(s) not on the bus after {self.config.boot_timeout_s:.0f} s: "
                + ", ".join(f"{self._by_id[i].name} (id {i})" for i in sorted(waiting))
            )
        for n in absent:
            _log(f"optional node {n.name} (id {n.node_id}) absent; its channels will be marked missing")
            self.expected = [e for e in self.expected if e.name != n.name]

    def _configure(self, network: canopen.Network, node_cfg: NodeConfig) -> canopen.RemoteNode:
        tables = BY_KIND[node_cfg.kind]
        node = network.add_node(node_cfg.node_id, str(EDS_DIR / f"{node_cfg.kind}.eds"))
        params: dict[str, float | int] = dict(node_cfg.parameters)
        if any(p.key == "sample_period" for p in tables.parameters):
            params.setdefault("sample_period", round(1e6 / self.config.sample_rate_hz))
        try:
            node.sdo.download(0x1017, 0, self.config.heartbeat_ms.to_bytes(2, "little"))
            for key, value in params.items():
                p = tables.parameter(key)
                data = p.encode(value)
                node.sdo.download(p.index, p.sub, data)
                back = node.sdo.upload(p.index, p.sub)
                if back != data:
                    raise GatewayError(f"{node_cfg.name}: {key} reads back {back.hex()} after writing {data.hex()}")
        except canopen.SdoAbortedError as exc:
            raise GatewayError(f"{node_cfg.name} (id {node_cfg.node_id}) refused its configuration: {exc}") from exc
        except canopen.SdoCommunicationError as exc:
            raise GatewayError(f"{node_cfg.name} (id {node_cfg.node_id}) does not answer SDO: {exc}") from exc
        _log(f"configured {node_cfg.name} (id {node_cfg.node_id}): {len(params)} parameters")
        return node

    def _supervise(self, msg: can.Message) -> None:
        cob = msg.arbitration_id
        if 0x701 <= cob <= 0x77F and len(msg.data) == 1:
            n = self._by_id.get(cob - 0x700)
            if n is None:
                return
            h = self.health[n.name]
            state = NMT_STATES.get(msg.data[0] & 0x7F, f"0x{msg.data[0]:02X}")
            if state == "BOOTUP":
                h.boots += 1
            h.state = state
            h.last_heartbeat_s = msg.timestamp
        elif 0x081 <= cob <= 0x0FF:
            n = self._by_id.get(cob - 0x80)
            if n is not None:
                self.health[n.name].emcy += 1
                _log(f"EMCY from {n.name}: {bytes(msg.data).hex()}")

    # --- the session ------------------------------------------------------------------------
    def run(self, samples: int, directory: Path) -> SessionSummary:
        """Record ``samples`` SYNCs worth of data into ``directory``."""
        cfg = self.config
        summary = SessionSummary(samples_expected=samples, recording=str(directory))
        bus = can.Bus(interface=cfg.can_interface, channel=cfg.can_channel)
        network = canopen.Network()
        recorder = Recorder(directory, self.expected)
        try:
            network.connect(interface=cfg.can_interface, channel=cfg.can_channel)
            self._wait_present(bus, recorder)
            nodes = [self._configure(network, n) for n in cfg.nodes if any(e.name == n.name for e in self.expected)]
            for node in nodes:
                node.nmt.send_command(0x01)  # start remote node
            self._wait_state(bus, recorder, "OPERATIONAL", timeout_s=3.0)
            if self.publisher is not None:
                self.publisher.event("start", samples_expected=samples, nodes=[e.name for e in self.expected],
                                     sample_rate_hz=cfg.sample_rate_hz)
            self._sample_loop(bus, recorder, samples, summary)
            for node in nodes:
                node.nmt.send_command(0x80)  # back to pre-operational: configuration stays
        finally:
            summary.nodes = {name: vars(h) for name, h in self.health.items()}
            recorder.write_summary(vars(summary))
            recorder.close()
            network.disconnect()
            bus.shutdown()
        if self.publisher is not None:
            self.publisher.event("end", **{k: v for k, v in vars(summary).items() if k != "nodes"})
        return summary

    def _wait_state(self, bus: can.BusABC, recorder: Recorder, state: str, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        names = [e.name for e in self.expected]
        while time.monotonic() < deadline:
            if all(self.health[n].state == state for n in names):
                return
            msg = bus.recv(timeout=0.05)
            if msg is not None:
                recorder.frame(msg)
                self._supervise(msg)
        late = [n for n in names if self.health[n].state != state]
        raise GatewayError(f"node(s) did not reach {state} within {timeout_s} s: {', '.join(late)}")

    def _emit(self, rec: Record, recorder: Recorder, summary: SessionSummary) -> None:
        summary.records += 1
        if rec.complete:
            summary.records_complete += 1
        else:
            summary.records_incomplete += 1
        recorder.record(rec)
        if self.publisher is not None:
            self.publisher.record(rec)

    def _sample_loop(self, bus: can.BusABC, recorder: Recorder, samples: int, summary: SessionSummary) -> None:
        cfg = self.config
        assembler = Assembler(self.expected)
        counter = SyncCounter()
        sync = SyncProducer(bus, cfg.sample_period_s)
        sync.start(count=samples)
        _log(f"SYNC started: {samples} at {cfg.sample_rate_hz:g} Hz")
        last_report = time.monotonic()
        last_sync = time.monotonic()
        try:
            while True:
                msg = bus.recv(timeout=0.05)
                now = time.monotonic()
                if msg is None:
                    if counter.sequence >= samples and now - last_sync > 0.5:
                        break
                    if now - last_sync > 2.0 + 10 * cfg.sample_period_s:
                        raise GatewayError(f"SYNC stopped after {counter.sequence} of {samples}")
                    continue
                recorder.frame(msg)
                cob = msg.arbitration_id
                if cob == SYNC_COB_ID and len(msg.data) == 1:
                    last_sync = now
                    seq, missed = counter.observe(msg.data[0])
                    if missed:
                        _log(f"SYNC counter gap: {missed} missed before sequence {seq}")
                    for rec in assembler.open(seq, msg.data[0], msg.timestamp):
                        self._emit(rec, recorder, summary)
                elif cob in assembler.by_cob:
                    node, pdo = assembler.by_cob[cob]
                    try:
                        values = pdo.decode(bytes(msg.data))
                    except struct.error:
                        self.health[node.name].bad_pdos += 1
                        continue
                    seq = counter.sequence_of(int(values["sync_counter"]))
                    done = assembler.add(seq, node, pdo, values)
                    if done is not None:
                        self._emit(done, recorder, summary)
                else:
                    self._supervise(msg)
                if now - last_report >= 1.0:
                    last_report = now
                    _log(f"{counter.sequence}/{samples} SYNCs, {summary.records_complete} complete records, "
                         f"{summary.records_incomplete} incomplete")
        finally:
            sync.stop()
        for rec in assembler.flush():
            self._emit(rec, recorder, summary)
        summary.syncs_seen = counter.sequence
        summary.sync_gaps = counter.gaps
        summary.syncs_missed = counter.missed
        summary.orphan_pdos = assembler.orphans
        if self.publisher is not None:
            summary.published = self.publisher.published
