"""Security of the shore link on loopback: mTLS, user/password and access control (issue 8).

Squad topology: a shore router listens (TLS, mutual authentication, user/password, ACL); boats and
users connect to it as clients. Direct topology: a boat gateway listens and a coach connects as a peer.
Hostile clients are opened *without* their local ACL (``local_acl=False``): what is asserted is what
the listening side enforces, not what a well-behaved client refrains from doing.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import pytest
import zenoh

from orac.gateway.commands import NO_REPLY, CommandServer, send_command
from orac.protocol.security import Squad, apply_client_security, apply_server_security
from tests.security.conftest import NODES, Sessions, base_config, free_port, wait_until

N_SAMPLES = 300


@dataclass
class Inbox:
    keys: list[str] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def __call__(self, sample: zenoh.Sample) -> None:
        with self.lock:
            self.keys.append(str(sample.key_expr))

    def count(self, prefix: str = "") -> int:
        with self.lock:
            return sum(1 for k in self.keys if k.startswith(prefix))


@dataclass
class Net:
    squad: Squad
    port: int
    sessions: Sessions
    client_mode: str = "client"

    def connect(self, identity: str, *, local_acl: bool = True, squad: Squad | None = None,
                mode: str | None = None) -> zenoh.Session:
        conf = base_config(mode or self.client_mode, connect=[f"tcp/127.0.0.1:{self.port}"])
        apply_client_security(conf, squad or self.squad, identity, local_acl=local_acl)
        return self.sessions.open(conf)


@pytest.fixture
def router(squad: Squad, sessions: Sessions) -> Iterator[tuple[Net, zenoh.Session]]:
    port = free_port()
    conf = apply_server_security(base_config("router", listen=[f"tcp/127.0.0.1:{port}"]), squad, "shore")
    r = sessions.open(conf)
    yield Net(squad, port, sessions), r


class BoatGateway:
    """What the gateway does on the link: publish samples and events, serve commands."""

    def __init__(self, session: zenoh.Session, boat: str) -> None:
        self.session = session
        self.boat = boat
        self.calls: list[tuple[str, dict[str, Any]]] = []
        self.lock = threading.Lock()

        def handler(name: str) -> Any:
            def run(**kw: Any) -> dict[str, Any]:
                with self.lock:
                    self.calls.append((name, kw))
                return {"ok": True}
            return run

        self.server = CommandServer(session, boat, {n: handler(n) for n in
                                                    ("start_session", "stop_session", "tare", "mark")}, nodes=NODES)
        self.publishers = {n: session.declare_publisher(f"orac/{boat}/sample/{n}",
                                                         congestion_control=zenoh.CongestionControl.BLOCK,
                                                         reliability=zenoh.Reliability.RELIABLE) for n in NODES}

    def wait_matching(self, timeout_s: float = 5.0) -> bool:
        # the stubs say bool; zenoh 1.x returns a MatchingStatus with .matching
        return wait_until(lambda: all(bool(getattr(p.matching_status, "matching", p.matching_status))
                                      for p in self.publishers.values()), timeout_s)

    def publish(self, n: int) -> None:
        for seq in range(n):
            for p in self.publishers.values():
                p.put(json.dumps({"seq": seq}))
        self.session.put(f"orac/{self.boat}/session", json.dumps({"event": "end", "samples": n}))


def refused_to_connect(net: Net, conf: zenoh.Config) -> bool:
    """True if a client with ``conf`` cannot open a session (client mode fails to connect)."""
    try:
        s = net.sessions.open(conf)
    except zenoh.ZError:
        return True
    s.close()
    return False


# -- (a) no valid certificate, no connection ---------------------------------------------------------------
def test_client_without_valid_credentials_cannot_connect(router: tuple[Net, zenoh.Session], squad: Squad,
                                                         other_squad: Squad) -> None:
    net, r = router
    ep = f"tcp/127.0.0.1:{net.port}"
    tls_ep = f"tls/127.0.0.1:{net.port}"

    plain = base_config("client", connect=[ep])
    assert refused_to_connect(net, plain), "plain TCP to the TLS listener"

    no_cert = base_config("client", connect=[tls_ep])
    no_cert.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(str(squad.ca_certificate)))
    no_cert.insert_json5("transport/auth/usrpwd/user", '"coach"')
    no_cert.insert_json5("transport/auth/usrpwd/password", json.dumps(squad.password("coach")))
    assert refused_to_connect(net, no_cert), "TLS with the right CA and password but no client certificate"

    foreign = apply_client_security(base_config("client", connect=[ep]), other_squad, "coach", verify_name=False)
    foreign.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(str(squad.ca_certificate)))
    foreign.insert_json5("transport/auth/usrpwd/password", json.dumps(squad.password("coach")))
    assert refused_to_connect(net, foreign), "certificate named 'coach' but from another CA"

    # the listener's certificate is checked as well: a client trusting another CA does not talk to it
    wrong_ca = apply_client_security(base_config("client", connect=[ep]), squad, "coach")
    wrong_ca.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(str(other_squad.ca_certificate)))
    assert refused_to_connect(net, wrong_ca), "client that does not trust the listener's CA"

    bad_pwd = apply_client_security(base_config("client", connect=[ep]), squad, "coach")
    bad_pwd.insert_json5("transport/auth/usrpwd/password", '"guess"')
    assert refused_to_connect(net, bad_pwd), "valid certificate, wrong password"

    no_pwd = apply_client_security(base_config("client", connect=[ep]), squad, "coach")
    no_pwd.insert_json5("transport/auth/usrpwd/user", "null")
    no_pwd.insert_json5("transport/auth/usrpwd/password", "null")
    assert refused_to_connect(net, no_pwd), "valid certificate, no password"

    assert r.info.links() == [], "the router holds no link from any of them"
    ok = net.connect("coach")
    assert [link.auth_identifier for link in r.info.links()] == ["coach"]
    ok.close()


# -- (b) (c) (d) in the squad topology ---------------------------------------------------------------------
@pytest.mark.parametrize("boat_mode", ["client", "peer"])
def test_rights_on_the_router(router: tuple[Net, zenoh.Session], boat_mode: str) -> None:
    """A boat connects as a client, or as a peer (it then starts without shore and reconnects by itself)."""
    net, _ = router
    boat = BoatGateway(net.connect("A", local_acl=False, mode=boat_mode), "A")
    coach = net.connect("coach")
    analyst = net.connect("analyst", local_acl=False)
    coach_in, analyst_in = Inbox(), Inbox()
    coach.declare_subscriber("orac/A/**", coach_in)
    coach.declare_subscriber("orac/B/**", coach_in)
    for key in ("orac/A/**", "orac/**", "orac/A/sample/seat1", "**"):
        analyst.declare_subscriber(key, analyst_in)
    assert boat.wait_matching(), "the coach's subscription reaches the boat"

    # (c) the coach receives every sample and the end event
    boat.publish(N_SAMPLES)
    expected = N_SAMPLES * len(NODES)
    assert wait_until(lambda: coach_in.count("orac/A/session") == 1, 10.0)
    assert coach_in.count("orac/A/sample/") == expected
    # (b) the analyst receives nothing (its messages travelled the same router, so they would be in by now)
    time.sleep(0.2)
    assert analyst_in.keys == []

    # (c) the coach's commands are accepted; invalid ones refused by the boat, with the reason
    r = send_command(coach, "A", "tare", node="seat1")
    assert r.accepted, r
    r = send_command(coach, "A", "tare", node="seat1", index=0x1017, subindex=0, value=0)
    assert not r.accepted and "takes no argument" in r.reason
    r = send_command(coach, "A", "mark", label="start piece 2")
    assert r.accepted, r
    # a non-whitelisted command is dropped by the router before it reaches the boat
    assert not send_command(coach, "A", "sdo_write", timeout_s=1.0, index=0x1017).accepted

    # (b) the analyst's commands are refused: dropped by the router, never seen by the boat
    n_calls = len(boat.calls)
    seen_by_boat = boat.server.accepted + boat.server.refused
    for name, args in (("start_session", {}), ("tare", {"node": "seat1"}), ("stop_session", {})):
        r = send_command(analyst, "A", name, timeout_s=1.0, **args)
        assert not r.accepted and r.reason == NO_REPLY
    assert len(boat.calls) == n_calls and boat.server.accepted + boat.server.refused == seen_by_boat
    assert [c[0] for c in boat.calls] == ["tare", "mark"]

    # (d) boat A cannot publish, or serve commands, under boat B's keys
    boat.session.put("orac/B/sample/seat1", json.dumps({"seq": 0, "forged": True}))
    boat.session.put("orac/B/session", json.dumps({"event": "end", "samples": 0}))
    forged = boat.session.declare_queryable("orac/B/command/**", lambda q: q.reply(q.key_expr, "forged"))
    boat.session.put("orac/A/session", json.dumps({"event": "sentinel"}))  # same path, sent after
    assert wait_until(lambda: coach_in.count("orac/A/session") == 2, 5.0)
    assert coach_in.count("orac/B/") == 0
    r = send_command(coach, "B", "start_session", timeout_s=1.0)
    assert not r.accepted and r.reason == NO_REPLY
    forged.undeclare()


def test_certificate_and_username_must_name_the_same_identity(router: tuple[Net, zenoh.Session],
                                                              squad: Squad) -> None:
    """The analyst's password with the coach's certificate connects, but matches no subject: no rights."""
    net, _ = router
    boat = BoatGateway(net.connect("A"), "A")
    conf = apply_client_security(base_config("client", connect=[f"tcp/127.0.0.1:{net.port}"]), squad, "coach",
                                 local_acl=False)
    conf.insert_json5("transport/auth/usrpwd/user", '"analyst"')
    conf.insert_json5("transport/auth/usrpwd/password", json.dumps(squad.password("analyst")))
    mixed = net.sessions.open(conf)
    inbox = Inbox()
    mixed.declare_subscriber("orac/A/**", inbox)
    coach_in = Inbox()
    net.connect("coach").declare_subscriber("orac/A/**", coach_in)
    assert boat.wait_matching()
    boat.publish(20)
    assert wait_until(lambda: coach_in.count("orac/A/session") == 1)
    time.sleep(0.2)
    assert inbox.keys == []
    assert send_command(mixed, "A", "start_session", timeout_s=1.0).reason == NO_REPLY
    assert boat.calls == []


def test_a_boat_cannot_subscribe_to_another_boat(router: tuple[Net, zenoh.Session]) -> None:
    net, _ = router
    a = BoatGateway(net.connect("A"), "A")
    b = BoatGateway(net.connect("B", local_acl=False), "B")
    spy = Inbox()
    b.session.declare_subscriber("orac/A/**", spy)
    coach_in = Inbox()
    net.connect("coach").declare_subscriber("orac/A/**", coach_in)
    assert a.wait_matching()
    a.publish(20)
    assert wait_until(lambda: coach_in.count("orac/A/session") == 1)
    time.sleep(0.2)
    assert spy.keys == []
    assert not send_command(b.session, "A", "stop_session", timeout_s=1.0).accepted
    assert a.calls == []


# -- direct topology: the boat listens, a coach connects as a peer -----------------------------------------
def test_boat_listening_directly(squad: Squad, other_squad: Squad, sessions: Sessions) -> None:
    port = free_port()
    boat_conf = apply_server_security(base_config("peer", listen=[f"tcp/127.0.0.1:{port}"]), squad, "A")
    boat = BoatGateway(sessions.open(boat_conf), "A")
    net = Net(squad, port, sessions, client_mode="peer")

    # (a) a peer with another CA's certificate opens (peers retry in the background) but gets no link
    intruder = net.connect("coach", squad=other_squad, local_acl=False)
    coach = net.connect("coach")
    analyst = net.connect("analyst", local_acl=False)
    assert wait_until(lambda: sorted(str(link.auth_identifier) for link in boat.session.info.links())
                      == ["analyst", "coach"], 5.0)
    assert intruder.info.transports() == []

    coach_in, analyst_in, intruder_in = Inbox(), Inbox(), Inbox()
    coach.declare_subscriber("orac/A/**", coach_in)
    analyst.declare_subscriber("orac/A/**", analyst_in)
    intruder.declare_subscriber("orac/A/**", intruder_in)
    assert boat.wait_matching()
    boat.publish(N_SAMPLES)
    assert wait_until(lambda: coach_in.count("orac/A/session") == 1, 10.0)
    assert coach_in.count("orac/A/sample/") == N_SAMPLES * len(NODES)
    time.sleep(0.2)
    assert analyst_in.keys == [] and intruder_in.keys == []

    assert send_command(coach, "A", "start_session").accepted
    assert send_command(analyst, "A", "stop_session", timeout_s=1.0).reason == NO_REPLY
    assert send_command(intruder, "A", "stop_session", timeout_s=0.5).reason == NO_REPLY
    assert boat.calls == [("start_session", {})]
