"""Scale-out on Zenoh routers (issue 16, item 2): a boat reaches a coach's shore station over three router
hops, launch -> club -> federation, each a Zenoh router with the squad's mutual TLS, user/password and ACL
(src/orac/protocol/security.py), as they run over a lake: the boat connects to the launch's router, the launch's router
to the club's, the club's to the federation's, and the coach's shore to the federation's. Live samples and
the history the shore fetches after a radio cut both cross all three hops; the shore store ends complete
and equal to the boat's record. An analyst (no rights) on the club router receives nothing."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

from orac.cli.squad import init_squad
from orac.gateway.assembler import NodeSample, Record
from orac.gateway.publisher import BoatLink, recorded_history
from orac.gateway.recorder import Recorder, SessionReader
from orac.protocol.security import apply_client_security, apply_server_security
from orac.shore.store import load_samples
from orac.shore.subscriber import ShoreSubscriber
from tests.security.conftest import Sessions, base_config, free_port, wait_until


def test_boat_to_shore_over_launch_club_and_federation(tmp_path: Path, sessions: Sessions) -> None:
    squad = init_squad(tmp_path / "squad", boats=("A",), coaches=("coach",), analysts=("analyst",),
                       router=("launch", "club", "federation"))  # fmt: skip
    ports = {name: free_port() for name in ("launch", "club", "federation")}
    upstream = {"launch": "club", "club": "federation", "federation": None}
    for name in ("federation", "club", "launch"):  # each router connects to the next one up
        up = upstream[name]
        conf = base_config("router", listen=[f"tcp/127.0.0.1:{ports[name]}"],
                           connect=[f"tcp/127.0.0.1:{ports[up]}"] if up else [])  # fmt: skip
        sessions.open(apply_server_security(conf, squad, name, upstream=[up] if up else []))
    boat = sessions.open(apply_client_security(
        base_config("client", connect=[f"tcp/127.0.0.1:{ports['launch']}"]), squad, "A"))
    coach = sessions.open(apply_client_security(
        base_config("client", connect=[f"tcp/127.0.0.1:{ports['federation']}"]), squad, "coach"))
    analyst = sessions.open(apply_client_security(
        base_config("client", connect=[f"tcp/127.0.0.1:{ports['club']}"]), squad, "analyst", local_acl=False))
    overheard: list[str] = []
    analyst.declare_subscriber("orac/**", lambda s: overheard.append(str(s.key_expr)))

    boat_dir = tmp_path / "boat"
    link = BoatLink(boat, "A", ["seat1"], recorded_history(boat_dir))
    shore = ShoreSubscriber(coach, "A", tmp_path / "shore", shore_id="coach", fetch_interval_s=0.3,
                            in_flight_margin=5)  # fmt: skip
    result: dict[str, Any] = {}

    def run_shore() -> None:
        try:
            result["summary"] = shore.run(timeout_s=10.0, progress=False)
        except BaseException as exc:  # reported by the test, not lost with the thread
            result["error"] = exc

    thread = threading.Thread(target=run_shore)
    thread.start()
    assert link.wait_for_subscribers(20), "the coach's subscription did not reach the boat over three hops"
    rec = Recorder(boat_dir / "s1", "s1", ["seat1"])
    link.event("start", session="s1", nodes=["seat1"], samples_expected=300, sample_rate_hz=100.0,
               schema=rec.schema.as_dict())  # fmt: skip
    for seq in range(1, 301):
        r = Record(seq, (seq - 1) % 240 + 1, 1.7e9 + seq / 100)
        r.samples["seat1"] = NodeSample("seat1", {"sync_counter": float((seq - 1) % 240 + 1), "position": seq * 1e-4},
                                        {1, 2})  # fmt: skip
        message = rec.record(r)
        if not 100 <= seq < 150:  # a radio cut between the boat and the launch: 100..149 never went out
            link.publish(message)
        if seq % 50 == 0:
            rec.sync()
            time.sleep(0.05)
    rec.close()
    link.event("end", syncs_seen=300)
    thread.join(timeout=60)
    assert not thread.is_alive() and "error" not in result, result.get("error")
    summary = result["summary"]
    link.close()
    assert summary.ended and summary.complete
    assert summary.fetched["seat1"] == 50 and summary.live["seat1"] == 250  # the cut came over the hops later
    boat_rows = list(SessionReader(boat_dir / "s1").samples("seat1"))
    assert load_samples(tmp_path / "shore", "seat1") == boat_rows
    assert wait_until(lambda: True, 0.5) and overheard == []  # the analyst has no rights on any hop
