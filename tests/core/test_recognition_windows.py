"""The original windowing (spec §5) is kept as ``recognition = "windows"``: pinned here.

The expected events were captured from the planner before gesture recognition existed
(main at c8011c9), with a recogniser whose answer depends on the window's content, so
any change to which points land in which window, or when, shows up.
"""

from __future__ import annotations

import json
import math
import random
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.characters import find_character
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog
from yolo_robot.scenario import parse_scenario
from yolo_robot.session import Session
from yolo_robot.shapes.base import Point, Recognition
from yolo_robot.vocab import Shape

from ..conftest import Played

_ORDER = Shape.drawable()


def _circle(n: int, r: float, turns: float = 1.0) -> str:
    pts = [
        [
            round(r * math.cos(2 * math.pi * turns * k / n) - r),
            round(r * math.sin(2 * math.pi * turns * k / n)),
        ]
        for k in range(n + 1)
    ]
    return str(pts)


#: Long and short drags with given points (a 5 s circle, a 4 s zig-zag, a 7 s loop run,
#: a 1.5 s line) and one shape drag.
SCENARIO = f"""
[[actions]]
at = 1.0
do = "hold"
[[actions]]
at = 1.1
do = "drag"
points = {_circle(40, 400.0)}
seconds = 5.0
[[actions]]
at = 6.4
do = "release"

[[actions]]
at = 20.0
do = "hold"
[[actions]]
at = 20.2
do = "drag"
points = [[0, 0], [200, 300], [400, 0], [600, 300], [800, 0], [1000, 300]]
seconds = 4.0
[[actions]]
at = 24.5
do = "release"

[[actions]]
at = 40.0
do = "hold"
[[actions]]
at = 40.1
do = "drag"
points = {_circle(120, 150.0, 3.0)}
seconds = 7.0
[[actions]]
at = 47.3
do = "release"

[[actions]]
at = 60.0
do = "hold"
[[actions]]
at = 60.1
do = "drag"
points = [[0, 0], [900, 40]]
seconds = 1.5
[[actions]]
at = 61.8
do = "release"

[[actions]]
at = 80.0
do = "hold"
[[actions]]
at = 80.1
do = "drag"
shape = "spikes"
seconds = 3.5
[[actions]]
at = 83.9
do = "release"
"""


class PathRecognizer:
    """Answers from the window's content (point count, extent), deterministically."""

    def classify(self, points: Sequence[Point]) -> Recognition:
        xs = [p[0] for p in points]
        ys = [p[1] for p in points]
        extent = max(max(xs) - min(xs), max(ys) - min(ys))
        k = (len(points) + int(extent) // 37) % len(_ORDER)
        return Recognition(_ORDER[k], round(len(points) / (len(points) + 10.0), 4))


_KEEP = (
    "shape",
    "confidence",
    "window",
    "points",
    "window_start",
    "role",
    "name",
    "technique",
    "answered_with",
    "duration",
    "trigger",
)


def pinned_view(p: Played) -> list[list[Any]]:
    """What the pin compares: touches, shapes and the behaviours they start, with causes."""
    seq = {r["seq"]: r["type"] for r in p.records if "seq" in r}
    out: list[list[Any]] = []
    for r in p.records:
        if r["type"] not in ("touch_start", "touch_end", "shape", "behavior_start"):
            continue
        if r["type"] == "behavior_start" and r["role"] not in ("creativity", "social"):
            continue
        row: list[Any] = [r["t"], r["type"]]
        row += [[k, r[k]] for k in _KEEP if k in r]
        row.append(seq.get(r.get("cause", -1), ""))
        out.append(row)
    return out


def _play(recognition: str | None) -> Played:
    sc = parse_scenario(tomllib.loads(SCENARIO), "pin.toml")
    world = SimWorld(sc.child_actions(random.Random(3)))
    session = Session(
        clock=VirtualClock(),
        character=find_character("barbie"),
        body=SimBody(world),
        recognizer=PathRecognizer(),
        seed=3,
        log=SessionLog(None),
        max_seconds=sc.last_time + 3600,
        recognition=recognition,
    )
    return Played(session, session.run(), world)


def test_windows_option_reproduces_the_original_windowing_event_for_event() -> None:
    pinned = json.loads((Path(__file__).parent / "data" / "windows_pin.json").read_text())
    p = _play("windows")
    got = pinned_view(p)
    # Only the creativity's cause moved: it now points at the shape event it answers.
    for row in (*pinned, *got):
        if ["role", "creativity"] in row:
            row[-1] = "?"
    assert got == pinned
    assert p.records[0]["recognition"] == "windows"
    by_seq = {r["seq"]: r for r in p.records}
    answers = [r for r in p.records if r["type"] == "behavior_start" and r["role"] == "creativity"]
    assert answers
    for r in answers:
        cause = by_seq[r["cause"]]
        assert cause["type"] == "shape" and cause["shape"] == r["shape"]


def test_the_default_is_gesture_recognition_of_the_whole_touch() -> None:
    p = _play(None)
    windows = _play("windows")
    assert p.records[0]["recognition"] == "gesture"
    shapes = [r for r in p.records if r["type"] == "shape"]
    final = [r for r in shapes if r["window"] == "gesture"]
    starts = [r["t"] for r in p.records if r["type"] == "touch_start"]
    ends = [r for r in p.records if r["type"] == "touch_end"]
    assert len(final) == len(starts) == 5
    for f, start, end in zip(final, starts, ends, strict=True):
        assert (f["t"], f["window_start"], f["window_end"]) == (end["t"], start, end["t"])
        assert f["cause"] == end["seq"]
        # the whole touch: all of its windows' positions (each window after the first
        # starts at the previous one's last position)
        parts = [
            r["points"]
            for r in windows.records
            if r["type"] == "shape" and start <= r["window_start"] < end["t"]
        ]
        assert f["points"] == sum(parts) - (len(parts) - 1)
        expected = PathRecognizer().classify(
            [(0.0, 0.0)] * f["points"]  # same count; extent differs, so check count only
        )
        assert f["confidence"] == expected.confidence
    held = [r for r in shapes if r["window"] == "held"]
    assert held and all(r["provisional"] is True for r in held)
    assert all(r["window_start"] in starts for r in held)  # the path so far, from the start
    # the answer is the gesture's shape, and the creativity points at it
    by_seq = {r["seq"]: r for r in p.records}
    answers = [r for r in p.records if r["type"] == "behavior_start" and r["role"] == "creativity"]
    assert answers
    for r in answers:
        cause = by_seq[r["cause"]]
        assert cause["type"] == "shape" and cause["window"] == "gesture"
        assert cause["shape"] == r["shape"]
