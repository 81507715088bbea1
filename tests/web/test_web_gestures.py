"""Drawing in the panel is answered as drawn: a clear zig-zag, rectangle, circle and loop,
with a mouse at desktop size and with a finger at phone size, at 1× (issue 11).

Paced in page time (``wait_for_timeout`` between moves); nothing asserts how fast anything
was. The answer is the gesture's shape (``window == "gesture"``), read after the release.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Any

import pytest

from tests.web.web_support import SimProcess

pytestmark = pytest.mark.browser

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


def _start(page: Any) -> None:
    page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    page.select_option("#character-select", "neutral")
    page.wait_for_function("document.getElementById('character-name').textContent === 'Neutral'")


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


def _draw(
    page: Any,
    shape: str,
    down: Callable[[float, float], None],
    move: Callable[[float, float], None],
    up: Callable[[float, float], None],
    px: float,
) -> dict[str, Any]:
    before = page.evaluate("yolo.state.shape ? yolo.state.shape.t : null")
    pos = page.evaluate("yolo.robotClientPos()")
    x0, y0 = pos["x"], pos["y"]
    path = _scale_to(SHAPES[shape](), px)
    down(x0, y0)
    page.wait_for_function("document.getElementById('touched').textContent === 'yes'")
    page.wait_for_timeout(100)
    step = 2500 / len(path)  # about 2.5 s of drawing, a child's pace
    ox, oy = path[0]
    for x, y in path:
        move(x0 + x - ox, y0 + y - oy)
        page.wait_for_timeout(step)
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


@pytest.mark.parametrize("shape", list(SHAPES))
def test_a_mouse_drawing_at_desktop_size_is_answered_as_drawn(page: Any, shape: str) -> None:
    _start(page)
    got = _draw(
        page,
        shape,
        lambda x, y: (page.mouse.move(x, y), page.mouse.down()),
        page.mouse.move,
        lambda x, y: page.mouse.up(),
        px=220,
    )
    assert got["shape"] == shape, got


@pytest.mark.parametrize("shape", list(SHAPES))
def test_a_finger_drawing_at_phone_size_is_answered_as_drawn(
    browser: Any, sim: SimProcess, shape: str
) -> None:
    # a fresh, running session at 1x, as the page fixture makes (a test before may have
    # paused it or sped it up)
    for msg in ({"type": "pause", "paused": False}, {"type": "speed", "value": 1}):
        assert sim.command(**msg)["type"] == "ok"
    # another character first, so that choosing Neutral starts a new session (the robot
    # back in the middle, not still answering the test before)
    assert sim.command(type="character", name="exuberant")["type"] == "ok"
    context = browser.new_context(
        viewport={"width": 390, "height": 844}, has_touch=True, is_mobile=True, bypass_csp=True
    )
    try:
        p = context.new_page()
        p.goto(sim.url)
        _start(p)
        cdp = context.new_cdp_session(p)

        def touch(kind: str, x: float, y: float) -> None:
            points = [] if kind == "touchEnd" else [{"x": x, "y": y}]
            cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

        got = _draw(
            p,
            shape,
            lambda x, y: touch("touchStart", x, y),
            lambda x, y: touch("touchMove", x, y),
            lambda x, y: touch("touchEnd", x, y),
            px=150,
        )
        assert got["shape"] == shape, got
    finally:
        context.close()
