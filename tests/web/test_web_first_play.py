"""The 12-gesture check of issue 24 in virtual time, through the real session the panel
runs: a circle, a zig-zag, a rectangle and a loop, three times each, drawn as the page
sends a pointer's drawing (the paths of the browser tests, 220 px at 300 px a metre,
3.5 s each), with the default character and a fixed seed. Read from the session's own log:
every one is recognised as drawn, and at least 9 of 12 get a mirror or contrast answer."""

from __future__ import annotations

import json
from pathlib import Path

from tests.web.stepping import draw, run_for
from tests.web.test_web_gestures import SHAPES, _scale_to
from yolo_robot import DEFAULT_CHARACTER
from yolo_robot.clock import ManualTime
from yolo_robot.shapes import load_recognizer
from yolo_robot.web.controller import PanelController

ORDER = ["circle", "spikes", "rect", "loops"] * 3


def play_twelve(
    seed: int, log_dir: Path, character: str = DEFAULT_CHARACTER
) -> list[dict[str, object]]:
    """The session's log records after the twelve gestures (the file as written)."""
    wall = ManualTime()
    c = PanelController(
        character, seed=seed, wall=wall, recognizer=load_recognizer(), log_dir=log_dir
    )
    c.start()
    try:
        run_for(c, wall, 0.5)
        for shape in ORDER:
            draw(c, wall, _scale_to(SHAPES[shape](), 220), px_per_metre=300, seconds=3.5)
            run_for(c, wall, 6.0)  # the child watches the answer
    finally:
        c.shutdown()
    (listed,) = c.sessions()
    _, data = c.session_log(str(listed["id"]))
    return [json.loads(line) for line in data.decode("utf-8").splitlines()]


def answers(records: list[dict[str, object]]) -> list[tuple[str, str]]:
    """(the gesture's shape, the role of the answer that followed it), one per release."""
    out = []
    shape = ""
    for r in records:
        if r["type"] == "shape" and r.get("window") == "gesture":
            shape = str(r["shape"])
        elif r["type"] == "behavior_start" and r.get("trigger") == "touch_end":
            out.append((shape, str(r["role"])))
    return out


def test_twelve_drawn_shapes_are_recognised_and_most_get_a_shape_answer(tmp_path: Path) -> None:
    records = play_twelve(seed=24, log_dir=tmp_path)
    got = answers(records)
    assert [s for s, _ in got] == ORDER  # all recognised as drawn, each answered once
    shaped = sum(role == "creativity" for _, role in got)
    assert shaped >= 9, got
    assert records[-1]["type"] == "session_end" and records[-1]["reason"] == "shutdown"
