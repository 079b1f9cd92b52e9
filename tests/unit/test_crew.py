"""The crew model (src/orac/protocol/crew.py): layouts of every boat type, node ids and names, overrides, and the
gateway configuration's ``boat_type`` expansion."""

from __future__ import annotations

import pytest

from orac.gateway.config import ConfigError, parse
from orac.protocol import crew as pc
from orac.protocol.generated import BY_KIND
from orac.sim.boats import BOATS, oar_layout

SINGLE_NODES = [("boat", 1, 0x10), ("seat", 1, 0x20), ("stretcher", 1, 0x50), ("hr", 1, 0x60),
                ("oarlock", 1, 0x30), ("oarangle", 1, 0x40), ("oarlock", 2, 0x31), ("oarangle", 2, 0x41)]


def test_the_single_keeps_its_ids_and_names() -> None:
    nodes = pc.crew_for("1x").nodes()
    assert [(n.kind, n.instance, n.node_id) for n in nodes] == SINGLE_NODES
    assert [n.name for n in nodes] == ["boat1", "seat1", "stretcher1", "hr1", "oarlock1", "oarangle1", "oarlock2",
                                       "oarangle2"]


@pytest.mark.parametrize("boat_type", pc.BOAT_TYPES)
def test_every_boat_type(boat_type: str) -> None:
    crew = pc.crew_for(boat_type)
    rowers = int(boat_type[0])
    assert crew.rowers == rowers and [s.number for s in crew.seats] == list(range(1, rowers + 1))
    assert crew.sculling == (boat_type[1] == "x") and crew.coxed == (boat_type[1] == "+")
    assert crew.seats[-1].is_stroke and sum(s.is_stroke for s in crew.seats) == 1
    oars = crew.oars
    assert [o.number for o in oars] == list(range(1, len(oars) + 1))
    if crew.sculling:  # both sides in every seat, bow side the odd oar
        assert len(oars) == 2 * rowers
        assert all([o.side for o in s.oars] == [pc.BOW_SIDE, pc.STROKE_SIDE] for s in crew.seats)
        assert all(s.side is None for s in crew.seats)
    else:  # one oar per seat, sides alternating, the stroke on stroke side
        assert len(oars) == rowers and crew.seats[-1].side == pc.STROKE_SIDE
        assert [s.side for s in crew.seats] == [pc.BOW_SIDE if k % 2 else pc.STROKE_SIDE for k in range(1, rowers + 1)]
        assert sum(o.side for o in oars) == 0  # balanced
    nodes = crew.nodes()
    assert len(nodes) == 1 + 3 * rowers + 2 * len(oars)
    assert len({n.node_id for n in nodes}) == len(nodes) and all(1 <= n.node_id <= 127 for n in nodes)
    for n in nodes:
        assert n.node_id == BY_KIND[n.kind].default_node_id + n.instance - 1
        if n.oar is not None:
            assert crew.seat_of_oar(n.oar) == n.seat
    assert crew.hull.mass_kg > 0 and 7.5 < crew.hull.length_m < 18.5 and 4.5 < crew.hull.typical_speed_m_s < 6.5
    # the simulator's boats are this model's
    assert oar_layout(BOATS[boat_type]) == [(o.number, o.seat, o.side) for o in oars]
    assert BOATS[boat_type].hull_mass_kg == crew.hull.mass_kg
    # the start event's description names the same crew
    assert pc.from_dict(crew.describe()) is crew


def test_overrides_and_absent_instruments() -> None:
    crew = pc.crew_for("8+")
    nodes = crew.nodes(overrides={"oarlock3": {"node_id": 0x70, "required": False}}, absent={"hr2", "oarangle8"})
    names = [n.name for n in nodes]
    assert "hr2" not in names and "oarangle8" not in names and len(nodes) == 39
    lock3 = next(n for n in nodes if n.name == "oarlock3")
    assert lock3.node_id == 0x70 and not lock3.required and lock3.seat == 3
    with pytest.raises(ValueError, match="hr9 not in a 8\\+ crew"):
        crew.nodes(absent={"hr9"})
    with pytest.raises(ValueError, match="oarlock9"):
        crew.nodes(overrides={"oarlock9": {"node_id": 0x70}})
    with pytest.raises(ValueError, match="already used by seat1"):
        crew.nodes(overrides={"oarlock3": {"node_id": 0x20}})
    with pytest.raises(ValueError, match="cannot be changed"):
        crew.nodes(overrides={"oarlock3": {"kind": "seat"}})
    with pytest.raises(ValueError, match="unknown boat type '3x'"):
        pc.crew_for("3x")
    with pytest.raises(ValueError, match="do not match"):
        pc.from_dict({**crew.describe(), "boat_type": "4-"})


def test_gateway_configuration_expands_a_boat_type() -> None:
    cfg = parse({"boat": "m8", "boat_type": "8+", "absent": ["hr3"],
                 "nodes": [{"kind": "oarlock", "instance": 2, "parameters": {"c0": 0.5}, "required": False},
                           {"kind": "seat", "instance": 8, "node_id": 0x7A}]})  # fmt: skip
    assert cfg.boat_type == "8+" and len(cfg.nodes) == 40
    by = {n.name: n for n in cfg.nodes}
    assert "hr3" not in by and by["seat8"].node_id == 0x7A and by["oarangle5"].node_id == 0x44
    assert not by["oarlock2"].required and by["oarlock2"].parameters == {"c0": 0.5} and by["oarlock2"].node_id == 0x31
    layout = cfg.layout()
    assert layout is not None and layout["boat_type"] == "8+" and "hr3" not in layout["nodes"]
    assert layout["nodes"]["seat8"]["node_id"] == 0x7A
    single = parse({"boat": "m1", "boat_type": "1x"})
    assert [(n.kind, n.instance, n.node_id) for n in single.nodes] == SINGLE_NODES
    assert parse({"boat": "m1", "nodes": [{"kind": "seat"}]}).layout() is None


@pytest.mark.parametrize(("raw", "message"), [
    ({"boat_type": "3x"}, "boat_type: unknown boat type"),
    ({"boat_type": "2x", "absent": ["hr3"]}, "absent: hr3 not in a 2x crew"),
    ({"boat_type": "2x", "absent": [3]}, "absent\\[0\\]"),
    ({"boat_type": "2x", "nodes": [{"kind": "oarlock", "instance": 5}]}, "nodes\\[0\\].instance: oarlock5 is not"),
    ({"boat_type": "2x", "absent": ["hr1"], "nodes": [{"kind": "hr", "instance": 1}]}, "listed in absent"),
    ({"boat_type": "2x", "nodes": [{"kind": "seat", "instance": 1, "node_id": 0x50}]}, "already used by"),
    ({"absent": ["hr1"]}, "absent: names instruments of a crew"),
])  # fmt: skip
def test_gateway_configuration_mistakes(raw: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        parse({"boat": "b", **raw})
