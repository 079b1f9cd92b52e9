"""The boat configuration names the key and the problem for every mistake."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from orac.gateway.config import ConfigError, load, parse


def _base() -> dict[str, Any]:
    return {"boat": "nzl-m1x", "nodes": [{"kind": "seat", "instance": 1, "node_id": 0x20}]}


def test_valid_configuration_loads_with_defaults() -> None:
    cfg = parse(_base())
    assert cfg.boat == "nzl-m1x" and cfg.sample_rate_hz == 100 and cfg.can_channel == "vcan0"
    assert cfg.nodes[0].name == "seat1" and cfg.nodes[0].node_id == 0x20
    assert cfg.time_period_s == 1.0 and parse({**_base(), "time_period_s": 0}).time_period_s == 0.0


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda c: c.pop("boat"), "boat: missing"),
        (lambda c: c.update(boat="bad key/with slash"), "boat: "),
        (lambda c: c.update(sample_rate_hz=0), "sample_rate_hz: 0.0 outside"),
        (lambda c: c["nodes"][0].update(kind="toaster"), "nodes[0].kind: unknown node kind 'toaster'"),
        (lambda c: c["nodes"][0].update(node_id=200), "nodes[0].node_id: 200 outside 1..127"),
        (lambda c: c["nodes"].append({"kind": "seat", "instance": 2, "node_id": 0x20}), "nodes[1].node_id: 32 already"),
        (lambda c: c["nodes"][0].update(parameters={"encoder_scale": 5.0}), "nodes[0].parameters.encoder_scale:"),
        (lambda c: c["nodes"][0].update(parameters={"warp": 1}), "nodes[0].parameters.warp: seat has no parameter"),
        (lambda c: c["nodes"][0].update(node_id="32"), "nodes[0].node_id: expected int"),
        (lambda c: c.update(tpdo_every={"rudder": {"2": 10}}), "tpdo_every.rudder: unknown node kind"),
        (lambda c: c.update(tpdo_every={"seat": {"3": 10}}), "tpdo_every.seat.3: seat has no TPDO 3"),
        (lambda c: c.update(tpdo_every={"seat": {"1": 10}}), "tpdo_every.seat.1: TPDO 1 carries the status"),
        (lambda c: c.update(tpdo_every={"seat": {"2": 7}}), "tpdo_every.seat.2: 7 must divide 240"),
        (lambda c: c["nodes"][0].update(tpdo_every={"x": 2}), "nodes[0].tpdo_every.x: a TPDO number"),
        (lambda c: c.update(time_period_s=0.01), "time_period_s: 0.01 s; give 0 (no TIME frames) or 0.1 to 3600"),
        (lambda c: c.update(time_period_s="1"), "time_period_s: expected int or float"),
    ],
)
def test_mistakes_are_named(mutate: Any, message: str) -> None:
    cfg = _base()
    mutate(cfg)
    with pytest.raises(ConfigError) as err:
        parse(cfg)
    assert message in str(err.value)


def test_unreadable_files_are_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load(tmp_path / "absent.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("boat = \n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load(bad)


def test_check_reports_the_bus_load_and_warns_above_60_percent(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from orac.gateway import cli

    single = tmp_path / "single.toml"
    single.write_text('boat = "b"\n[[nodes]]\nkind = "seat"\ninstance = 1\nnode_id = 0x20\n')
    assert cli.main(["--config", str(single), "--check"]) == 0
    out = capsys.readouterr()
    assert "CAN bus load" in out.out and "warning" not in out.err
    crowded = tmp_path / "crowded.toml"
    crowded.write_text('boat = "b"\nsample_rate_hz = 500\n' + "".join(
        f'[[nodes]]\nkind = "oarangle"\ninstance = {i}\nnode_id = {0x40 + i}\n' for i in range(1, 9)))
    assert cli.main(["--config", str(crowded), "--check"]) == 0
    assert "above 60 %" in capsys.readouterr().err


def test_tpdo_every_by_kind_and_per_node() -> None:
    cfg = _base()
    cfg["nodes"].append({"kind": "seat", "instance": 2, "node_id": 0x21, "tpdo_every": {"2": 1}})
    cfg["tpdo_every"] = {"seat": {"2": 10}}
    nodes = parse(cfg).nodes
    assert nodes[0].tpdo_every == {2: 10} and nodes[1].tpdo_every == {}  # the node's own setting wins
