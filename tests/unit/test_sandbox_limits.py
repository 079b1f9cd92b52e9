"""The sandbox's host-side guards: the mapping limit User-Mode Linux needs, and why a guest process died."""

from __future__ import annotations

from pathlib import Path

import pytest

from orac import sandbox


def test_map_count_is_raised_to_one_mapping_per_guest_page(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    knob = tmp_path / "max_map_count"
    knob.write_text("65530\n")
    monkeypatch.setattr(sandbox, "MAX_MAP_COUNT", knob)
    assert sandbox.ensure_map_count(8192) is None
    assert int(knob.read_text()) == 8192 * 256 + 65536
    knob.write_text("99999999\n")  # never lowered
    assert sandbox.ensure_map_count(8192) is None and int(knob.read_text()) == 99999999


def test_map_count_that_cannot_be_raised_is_a_clear_warning(monkeypatch: pytest.MonkeyPatch) -> None:
    knob = Path("/proc/sys/kernel/ngroups_max")  # an integer no one may write, root included
    if not knob.exists():
        pytest.skip("no /proc/sys here")
    monkeypatch.setattr(sandbox, "MAX_MAP_COUNT", knob)
    have = int(knob.read_text())
    warning = sandbox.ensure_map_count(1024)
    assert warning is not None, "a limit that stays low must be said"
    assert f"sysctl -w vm.max_map_count={1024 * 256 + 65536}" in warning and f"{have // 256} MB" in warning


def test_kernel_log_excerpt_names_the_killer() -> None:
    log = "\n".join(["[    0.0] Memory: 8212208K available",
                     "[ 1771.7] do_syscall_stub : ret = -12",
                     "[ 1771.7] UML ran out of memory on the host side! This can happen due to a memory limitation",
                     "[ 1800.0] Out of memory: Killed process 42 (python)"])  # fmt: skip
    lines = sandbox.kernel_log_excerpt(log)
    assert lines == [log.splitlines()[2].strip(), log.splitlines()[3].strip()]
