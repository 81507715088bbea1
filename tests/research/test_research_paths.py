"""Raw movement in the log: a ``path`` event per touch and per moving behaviour, read back
to the very points the planner classified, and re-classified with ``--from-log``."""

from __future__ import annotations

import random
from collections.abc import Sequence
from pathlib import Path

import pytest

from tests.research.research_helpers import StubRecognizer
from yolo_robot.apps.cli import main
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import find_character
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog, read_log
from yolo_robot.research.paths import drive_paths, driven_points, shape_windows, touch_paths
from yolo_robot.scenario import find_scenario
from yolo_robot.session import Session
from yolo_robot.shapes.base import Point, Recognition


class Recording(StubRecognizer):
    """Remembers every window it was asked about."""

    def __init__(self) -> None:
        self.seen: list[list[Point]] = []

    def classify(self, points: Sequence[Point]) -> Recognition:
        self.seen.append([(float(x), float(y)) for x, y in points])
        return super().classify(points)


def _run(tmp_path: Path, rec: Recording, scenario: str = "football") -> list[dict]:
    sc = find_scenario(scenario)
    ch = find_character("exuberant")
    log = SessionLog(tmp_path / "s.jsonl")
    Session(
        clock=VirtualClock(),
        character=ch,
        body=SimBody(SimWorld(sc.child_actions(random.Random(4)))),
        recognizer=rec,
        seed=4,
        log=log,
        max_seconds=sc.last_time + ch.creativity.total_seconds + 600,
    ).run()
    return list(read_log(tmp_path / "s.jsonl"))


def test_touch_paths_give_back_the_planners_windows_exactly(tmp_path: Path) -> None:
    rec = Recording()
    records = _run(tmp_path, rec)
    touches = [r for r in records if r["type"] == "touch_end"]
    paths = [r for r in records if r["type"] == "path" and r["source"] == "touch"]
    assert len(paths) == len(touches) > 3
    by_seq = {r["seq"]: r for r in records}
    for p in paths:  # one per touch, right after it, caused by it, integers only
        assert by_seq[p["cause"]]["type"] == "touch_end"
        assert all(isinstance(v, int) for v in p["dt"] + p["dx"] + p["dy"])
        assert len(p["dt"]) == len(p["dx"]) == len(p["dy"])
    windows = shape_windows(records)
    shapes = [r for r in records if r["type"] == "shape"]
    assert len(windows) == len(shapes) > 3
    # the recogniser saw windows for every shape event (and maybe some answered "none")
    seen = {tuple(w) for w in rec.seen}
    for w in windows:
        assert tuple(w.points) in seen
    # the whole touch path ends where the sensor counts sum to
    for p, tp in zip(paths, touch_paths(records), strict=True):
        assert tp.points[-1] == (float(sum(p["dx"])), float(sum(p["dy"])))
        assert tp.times[0] == p["t0"] and tp.end == p["t"]


def test_drive_paths_hold_the_wheel_commands_of_moving_behaviours(tmp_path: Path) -> None:
    records = _run(tmp_path, Recording())
    drives = drive_paths(records)
    assert drives
    starts = {r["id"]: r for r in records if r["type"] == "behavior_start"}
    for d in drives:
        moves = [p for p in starts[d.behavior_id]["parts"] if "move" in p]
        assert moves, "only behaviours that move have a drive path"
        assert all(max(abs(v) for v in duty) <= 0.9 for duty in d.duties)
        pts = driven_points(d)
        assert pts[0] == (d.start, 0.0, 0.0) and pts[-1][0] == pytest.approx(d.end)


def test_shapes_classify_and_evaluate_from_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "s.jsonl"
    assert main(["simulate", "-q", "--seed", "2", "--log", str(log)]) == 0
    records = list(read_log(log))
    n = sum(r["type"] == "shape" for r in records)
    capsys.readouterr()
    assert main(["shapes", "classify", str(log), "--from-log"]) == 0
    out = capsys.readouterr().out
    # the session used the default model: re-classifying its windows gives the same answers
    assert f"{n} of {n} windows recognised as logged" in out
    assert out.count("(whole path,") == sum(r["type"] == "touch_end" for r in records)
    assert main(["shapes", "evaluate", "--from-log", str(log)]) == 0
    assert f"{n} traces, accuracy 100.0 %" in capsys.readouterr().out


def test_a_logged_unsure_gesture_is_reclassified_as_the_robot_answered_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The gesture limits apply on re-classification too: "none" (unsure) stays "none"."""
    log = tmp_path / "s.jsonl"
    args = ["simulate", "-q", "-c", "exuberant", "-s", "football", "--seed", "41"]
    assert main([*args, "--log", str(log)]) == 0
    records = list(read_log(log))
    shapes = [r for r in records if r["type"] == "shape"]
    assert any(r.get("reason") == "unsure" for r in shapes), "the seed no longer has one"
    capsys.readouterr()
    assert main(["shapes", "classify", str(log), "--from-log"]) == 0
    out = capsys.readouterr().out
    assert f"{len(shapes)} of {len(shapes)} windows recognised as logged" in out
