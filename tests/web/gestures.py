"""Gestures drawn on the mat by a hand (mouse or finger): clear paths of each shape and
one way to draw them, shared by the browser tests."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable
from typing import Any

Path_ = list[tuple[float, float]]


def _zigzag() -> Path_:
    verts = [(0.0, 0.0)] + [(40.0 * (i + 1), 100.0 if i % 2 == 0 else 0.0) for i in range(5)]
    return _dense(verts, 12)


def _rectangle() -> Path_:
    return _dense([(0, 0), (170, 0), (170, 110), (0, 110), (0, 0), (20, 0)], 16)


def _circle() -> Path_:
    return [
        (70 * math.cos(2 * math.pi * k / 72), 70 * math.sin(2 * math.pi * k / 72))
        for k in range(73)
    ]


def _loops() -> Path_:
    return [
        (30 * t - 45 * math.sin(t), -45 * math.cos(t))
        for t in (6 * math.pi * k / 120 for k in range(121))
    ]


def _dense(verts: list[tuple[float, float]], per: int) -> Path_:
    out: Path_ = []
    for (x0, y0), (x1, y1) in itertools.pairwise(verts):
        out += [(x0 + (x1 - x0) * k / per, y0 + (y1 - y0) * k / per) for k in range(per)]
    return [*out, verts[-1]]


SHAPES: dict[str, Callable[[], Path_]] = {
    "spikes": _zigzag,
    "rect": _rectangle,
    "circle": _circle,
    "loops": _loops,
}


def _answer(page: Any, before: Any) -> dict[str, Any]:
    """The gesture's shape once the panel has it (a new one, after the release)."""
    page.wait_for_function(
        "prev => { const s = yolo.state && yolo.state.shape;"
        " return s && s.window === 'gesture' && s.t !== prev; }",
        arg=before,
        timeout=15000,
    )
    got: dict[str, Any] = page.evaluate("yolo.state.shape")
    return got


def _scale_to(path: Path_, px: float) -> Path_:
    xs, ys = [p[0] for p in path], [p[1] for p in path]
    ext = max(max(xs) - min(xs), max(ys) - min(ys))
    return [(x * px / ext, y * px / ext) for x, y in path]


def draw(
    page: Any,
    shape: str,
    down: Callable[[float, float], None],
    move: Callable[[float, float], None],
    up: Callable[[float, float], None],
    px: float,
    seconds: float = 2.5,
    midway: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """Draw ``shape`` with the held robot, ``px`` across, in ``seconds`` (a child's pace);
    the shape the panel answers, read after the release. ``midway`` runs half way through
    (a screenshot of the robot held)."""
    before = page.evaluate("yolo.state.shape ? yolo.state.shape.t : null")
    # where the robot is, once the view no longer glides after it (an answer may have
    # driven it off the middle): a hand aims at a robot that stays put on the screen
    page.wait_for_function("!yolo.gliding()")
    pos = page.evaluate("yolo.robotClientPos()")
    x0, y0 = pos["x"], pos["y"]
    path = _scale_to(SHAPES[shape](), px)
    down(x0, y0)
    page.wait_for_function("document.getElementById('touched').textContent === 'yes'")
    page.wait_for_timeout(100)
    # Paced by the clock, not by a wait after each move: the moves' own round trips
    # would stretch the gesture (a pace, never a measurement).
    step = seconds / len(path)
    ox, oy = path[0]
    began = time.monotonic()
    for i, (x, y) in enumerate(path, 1):
        move(x0 + x - ox, y0 + y - oy)
        if midway is not None and i == len(path) // 2:
            midway()
            began = time.monotonic() - i * step  # the pause is not part of the pace
        ahead = began + i * step - time.monotonic()
        if ahead > 0.001:
            page.wait_for_timeout(1000 * ahead)
    page.wait_for_timeout(200)
    lx, ly = path[-1]
    up(x0 + lx - ox, y0 + ly - oy)
    page.wait_for_function("document.getElementById('touched').textContent === 'no'")
    got = _answer(page, before)
    # the card shows the final answer, not a provisional one
    page.wait_for_function(
        "s => document.getElementById('shape').dataset.shape === s"
        " && document.getElementById('shape').dataset.provisional === 'false'",
        arg=got["shape"],
    )
    return got


Point = Callable[[float, float], None]


def mouse_hand(page: Any) -> tuple[Point, Point, Point]:
    """Press, move and lift as a mouse does."""

    def down(x: float, y: float) -> None:
        page.mouse.move(x, y)
        page.mouse.down()

    def move(x: float, y: float) -> None:
        page.mouse.move(x, y)

    def up(x: float, y: float) -> None:
        page.mouse.up()

    return down, move, up


def finger_hand(page: Any) -> tuple[Point, Point, Point]:
    """Press, move and lift as a finger does (CDP touch events: a phone's touch screen)."""
    cdp = page.context.new_cdp_session(page)

    def touch(kind: str, x: float, y: float) -> None:
        points = [] if kind == "touchEnd" else [{"x": x, "y": y}]
        cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

    return (
        lambda x, y: touch("touchStart", x, y),
        lambda x, y: touch("touchMove", x, y),
        lambda x, y: touch("touchEnd", x, y),
    )
