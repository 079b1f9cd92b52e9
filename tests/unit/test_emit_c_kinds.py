"""The C generator's shared parts: the communication defaults written once, one encoder per scaled PDO field,
and the list of kinds (C table and CMake list) taken from src/orac/protocol/nodes/ alone."""

from __future__ import annotations

import re

from orac.protocol import emit_c, model


def _initialisers(text: str) -> dict[str, str]:
    """`.member = value` of a generated defaults initialiser (or of CO_COMM_DEFAULTS), member -> value."""
    return dict(re.findall(r"^\s*\.(comm\.[\w\[\]\.]+) = ([^,]+),", text, re.M))


def test_communication_defaults_once_and_per_kind_only_where_kinds_differ() -> None:
    nodes = model.load_all()
    core = emit_c.emit_core(nodes)
    shared = _initialisers(core["nodes/core/generated/co_comm_defaults.h"])
    assert shared, "CO_COMM_DEFAULTS is empty"
    own_by_kind = {}
    for node in nodes:
        source = emit_c.emit(node)[f"nodes/apps/{node.name}/generated/od_{node.name}.c"]
        own = _initialisers(source)
        own_by_kind[node.name] = own
        assert "CO_COMM_DEFAULTS" in source, node.name
        assert not set(own) & set(shared), f"{node.name} sets a shared default again"
        # together: every communication entry of the node, with its own default
        expected = {member: value.split(",")[0] for member, value in emit_c._comm_defaults(node).items()}
        assert {**shared, **own} == expected, node.name
    # a member a kind sets itself is one where at least two kinds differ
    for member in set().union(*own_by_kind.values()):
        values = {own.get(member, shared.get(member)) for own in own_by_kind.values()}
        assert len(values) > 1, member


def test_one_encoder_per_scaled_field() -> None:
    for node in model.load_all():
        header = emit_c.emit(node)[f"nodes/apps/{node.name}/generated/od_{node.name}.h"]
        scaled = [e for o in node.objects for e in o.entries if e.scale != 1.0]
        encoders = re.findall(rf"static inline \w+ od_{node.name}_encode_(\w+)\(double value, bool \*clipped\)",
                              header)
        assert len(encoders) == len(scaled) == len(set(encoders)), node.name
        assert header.count("co_quantise(") == len(scaled), node.name


def test_the_kinds_are_the_protocol_nodes() -> None:
    nodes = model.load_all()
    files = emit_c.emit_apps(nodes)
    kinds = [node.name for node in nodes]
    cmake = files["nodes/generated/kinds.cmake"]
    assert re.search(r"^set\(ORAC_KINDS (.*)\)$", cmake, re.M).group(1).split() == kinds  # type: ignore[union-attr]
    table = files["nodes/generated/co_apps.c"]
    assert re.findall(r"&co_app_(\w+)", table) == kinds
    assert f"#define CO_APP_KINDS {len(kinds)}u" in files["nodes/generated/co_apps.h"]
