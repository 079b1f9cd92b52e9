"""Fixtures for the security tests: one squad per session, free loopback ports, Zenoh configs."""

from __future__ import annotations

import json
import socket
import time
from collections.abc import Callable, Iterator

import pytest
import zenoh

from orac.cli.squad import init_squad
from orac.protocol.security import Squad

BOATS = ("A", "B")
NODES = ("seat1", "oar1")


@pytest.fixture(scope="session")
def squad(tmp_path_factory: pytest.TempPathFactory) -> Squad:
    return init_squad(tmp_path_factory.mktemp("squad") / "club", boats=BOATS, coaches=("coach",),
                      analysts=("analyst",))


@pytest.fixture(scope="session")
def other_squad(tmp_path_factory: pytest.TempPathFactory) -> Squad:
    """A second squad (another CA) whose identities have the same names."""
    return init_squad(tmp_path_factory.mktemp("squad") / "rivals", boats=BOATS, coaches=("coach",),
                      analysts=("analyst",))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def base_config(mode: str, listen: list[str] | None = None, connect: list[str] | None = None) -> zenoh.Config:
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(mode))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("listen/endpoints", json.dumps(listen or []))
    conf.insert_json5("connect/endpoints", json.dumps(connect or []))
    return conf


def wait_until(cond: Callable[[], bool], timeout_s: float = 5.0, step_s: float = 0.01) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(step_s)
    return cond()


class Sessions:
    """Opens Zenoh sessions and closes them all at the end of a test."""

    def __init__(self) -> None:
        self.opened: list[zenoh.Session] = []

    def open(self, conf: zenoh.Config) -> zenoh.Session:
        s = zenoh.open(conf)
        self.opened.append(s)
        return s

    def close(self) -> None:
        for s in reversed(self.opened):
            s.close()


@pytest.fixture
def sessions() -> Iterator[Sessions]:
    box = Sessions()
    try:
        yield box
    finally:
        box.close()
