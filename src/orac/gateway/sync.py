"""SYNC production and SYNC-counter bookkeeping.

The gateway produces SYNC (COB-ID 0x80) with a counter 1..``overflow`` in
its single data byte (CiA 301 0x1019). On SocketCAN the frames are sent by
the kernel's broadcast manager (python-can ``send_periodic`` with the whole
list of counted frames), so the period does not depend on this process
being scheduled.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import can

SYNC_COB_ID = 0x80
DEFAULT_OVERFLOW = 240


def sync_frames(overflow: int = DEFAULT_OVERFLOW) -> list[can.Message]:
    """One cycle of counted SYNC frames: counters 1..overflow."""
    if not 2 <= overflow <= 240:
        raise ValueError(f"SYNC counter overflow {overflow} outside 2..240 (CiA 301)")
    return [can.Message(arbitration_id=SYNC_COB_ID, data=[c], is_extended_id=False) for c in range(1, overflow + 1)]


class SyncProducer:
    """Kernel-timed SYNC: exactly ``count`` frames (or endless) at ``period_s``."""

    def __init__(self, bus: can.BusABC, period_s: float, overflow: int = DEFAULT_OVERFLOW) -> None:
        self._bus = bus
        self.period_s = period_s
        self.overflow = overflow
        self._task: can.broadcastmanager.CyclicSendTaskABC | None = None

    def prepare(self, count: int | None = None) -> None:
        """Set the task up without starting it (its broadcast-manager socket opened): :meth:`start` is then one
        write to the kernel, so several buses' producers start close together (:class:`SyncGroup`)."""
        frames = sync_frames(self.overflow)
        # python-can sends int(duration / period) frames: half a period of margin makes it exact
        duration = None if count is None else (count + 0.5) * self.period_s
        self._task = self._bus.send_periodic(frames, self.period_s, duration=duration, store_task=True,
                                             autostart=False)

    def start(self, count: int | None = None) -> None:
        """Start producing (prepared first unless :meth:`prepare` was called); with ``count``, stop by itself after
        that many SYNCs."""
        if self._task is None:
            self.prepare(count)
        assert self._task is not None
        task: Any = self._task
        task.start()

    def stop(self) -> None:
        if self._task is not None:
            self._task.stop()
            self._task = None


class SyncGroup:
    """One SYNC counter on several buses (a crew split over bow and stern buses, docs/bus.md): a kernel-timed
    producer per bus, started back to back with the same period and the same list of counted frames, so the
    k-th SYNC carries the same counter on every bus. The broadcast manager's timers of one kernel share its
    clock: the buses do not drift apart, they keep the offset they started with (the gateway sees each
    bus's SYNC instant in its echo's kernel time stamp)."""

    def __init__(self, buses: list[can.BusABC], period_s: float, overflow: int = DEFAULT_OVERFLOW) -> None:
        if not buses:
            raise ValueError("a SYNC group needs at least one bus")
        self.producers = [SyncProducer(bus, period_s, overflow) for bus in buses]

    def start(self, count: int | None = None) -> None:
        # every task set up first (python-can opens each bus's broadcast-manager socket, measured 60-77 ms per
        # task in a loaded User-Mode Linux), then started back to back: the buses' first SYNCs go out together
        for producer in self.producers:
            producer.prepare(count)
        for producer in self.producers:
            producer.start(count)

    def stop(self) -> None:
        for producer in self.producers:
            producer.stop()


@dataclass
class SyncCounter:
    """Turns the 1..overflow SYNC counter into a sequence number 1, 2, 3 ...

    ``observe`` is called for every SYNC seen on the bus; it returns the new
    sequence number and how many SYNCs were missed before it (counter gap).
    """

    overflow: int = DEFAULT_OVERFLOW
    sequence: int = 0
    last_counter: int = 0
    gaps: int = 0
    missed: int = 0

    def observe(self, counter: int) -> tuple[int, int]:
        if not 1 <= counter <= self.overflow:
            raise ValueError(f"SYNC counter {counter} outside 1..{self.overflow}")
        if self.sequence == 0:
            step = counter  # the first SYNC of a session carries counter 1
        else:
            step = (counter - self.last_counter) % self.overflow
            if step == 0:
                step = self.overflow
        missed = step - 1
        if missed:
            self.gaps += 1
            self.missed += missed
        self.sequence += step
        self.last_counter = counter
        return self.sequence, missed

    def sequence_of(self, counter: int) -> int:
        """Sequence number of the most recent SYNC that carried ``counter``."""
        back = (self.last_counter - counter) % self.overflow
        return self.sequence - back
