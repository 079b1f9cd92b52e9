"""The guide of `orac calibrate oarangle --live` without a bus: pose by pose, checked as recorded, a
failed pose explained and recorded again (interactive), the result identical to the recorded-file fit."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from orac.instruments.oarangle import calibrate as cal
from orac.instruments.oarangle import live
from sim import scenario

SAMPLES = 10


@pytest.fixture(scope="module")
def bench(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("sim")
    scenario.generate(out, seconds=1.0, seed=5)
    rec = cal.read_record(out / "calibration" / "oarangle-1-12orient.csv")
    return {k: v[rec["sample"] < SAMPLES] for k, v in rec.items()}


def _rows(record: dict[str, np.ndarray], pose: int) -> np.ndarray:
    sel = record["orientation"] == pose
    return np.column_stack([record[c][sel] for c in live.COLUMNS])


def test_instructions_name_the_axis_up_and_along_the_edge() -> None:
    assert live.pose_instructions(0, 0) == "enclosure +Z up, +X along the rig's X edge"
    assert live.pose_instructions(0, 1) == "enclosure +Z up, -X along the rig's X edge"  # turned about Z_F
    assert live.pose_instructions(1, 0) == "enclosure +Y up, +Z along the rig's X edge"


def test_a_moved_pose_is_explained_and_recorded_again(bench: dict[str, np.ndarray]) -> None:
    moving = _rows(bench, 2).copy()
    j = live.COLUMNS.index("oar_acc_y")
    moving[:, j] += np.linspace(-300, 300, SAMPLES).round()  # the cube rocked while pose 3 was recorded

    def samples() -> Iterator[np.ndarray]:
        for k in range(12):
            if k == 2:
                yield from moving
            yield from _rows(bench, k)

    it = samples()
    prompts: list[str] = []
    said: list[str] = []
    record = live.guided_record(lambda: next(it), SAMPLES, prompts.append, said.append)
    assert len(prompts) == 13 and prompts[2] == prompts[3]  # pose 3 asked for twice
    assert prompts[0].startswith("pose 1 of 12: enclosure +Z up")
    assert any("pose 3: the cube moved" in m and "recording pose 3 again" in m for m in said)
    for c in live.COLUMNS:
        np.testing.assert_array_equal(record[c], bench[c])
    assert cal.calibrate(record)[0] == cal.calibrate(bench)[0]


def test_without_a_prompt_a_bad_pose_ends_the_run(bench: dict[str, np.ndarray]) -> None:
    dead = _rows(bench, 0).copy()
    dead[:, live.COLUMNS.index("rig_mag_z")] = cal.CODE_MAX  # a disconnected axis reads full scale
    rows = iter([*dead, *(r for k in range(1, 12) for r in _rows(bench, k))])
    with pytest.raises(cal.CalibrationError, match=r"pose 1: rig_mag_z at full scale"):
        live.guided_record(lambda: next(rows), SAMPLES, None, lambda _m: None)


def test_an_interactive_pose_that_keeps_failing_gives_up(bench: dict[str, np.ndarray]) -> None:
    wrong = _rows(bench, 5)  # pose 6 given every time pose 1 is asked for

    def read() -> np.ndarray:
        row: np.ndarray = wrong[0]
        return row

    with pytest.raises(cal.CalibrationError, match=r"pose 1: gravity is \d+ deg .*\(3 attempts\)"):
        live.guided_record(read, SAMPLES, lambda _t: None, lambda _m: None)


def test_record_round_trips_through_the_csv(bench: dict[str, np.ndarray], tmp_path: Path) -> None:
    path = tmp_path / "r.csv"
    live.save_record(bench, path)
    back = cal.read_record(path)
    for c in ("placement", "turn", *live.COLUMNS):
        np.testing.assert_array_equal(back[c], bench[c])
