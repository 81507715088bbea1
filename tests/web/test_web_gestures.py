"""Twelve shapes drawn on the mat, as a family's first play: a circle, zig-zag, rectangle
and loop, three of each, 3 s each at 1x, by mouse at 1280x800 and by finger on a 390x844
phone (issues 11 and 24). Every one is recognised as drawn, and the default character
answers at least 9 of the 12 with a shape (a mirror or a contrast), read from the
session's own log.

Paced in page time (``wait_for_timeout`` between moves); nothing asserts how fast anything
was. The sim runs with a fixed seed and each size starts a new session, so the social or
creative choices are the same on every run: the count cannot change by chance.
"""

from __future__ import annotations

import json
import time
import urllib.request
from typing import Any

import pytest

from tests.web.gestures import SHAPES, _scale_to, draw, finger_hand, mouse_hand
from tests.web.web_support import SimProcess, open_page
from yolo_robot.apps.options import DEFAULT_CHARACTER
from yolo_robot.characters import find_character

pytestmark = pytest.mark.browser
# The paths were defined here before tests/web/gestures.py: other tests import them from here.
__all__ = ["SHAPES", "_scale_to"]

ORDER = ["circle", "spikes", "rect", "loops"] * 3
HANDS = {"desktop": (mouse_hand, 220), "phone": (finger_hand, 150)}
ANSWERS = ("social", "creativity")


def session_log(sim: SimProcess) -> list[dict[str, Any]]:
    with urllib.request.urlopen(sim.url + "api/log", timeout=10) as r:
        return [json.loads(line) for line in r.read().decode().splitlines() if line.strip()]


@pytest.mark.parametrize("size", list(HANDS))
def test_twelve_shapes_are_recognised_as_drawn_and_answered_with_shapes(
    browser: Any, sim: SimProcess, size: str
) -> None:
    began = time.monotonic()
    page = open_page(browser, sim, size, character=DEFAULT_CHARACTER)
    hand, px = HANDS[size]
    try:
        for shape in ORDER:
            got = draw(page, shape, *hand(page), px=px, seconds=3.0)
            assert got["shape"] == shape, got
            # its answer has begun (the first waits for the hello) before the next touch
            page.wait_for_function(
                "([t, roles]) => yolo.events.some(e => e.type === 'behavior_start'"
                " && roles.includes(e.role) && e.t >= t)",
                arg=[got["t"], list(ANSWERS)],
                timeout=15000,
            )
    finally:
        page.context.close()
    log = session_log(sim)
    assert log[0]["character"] == find_character(DEFAULT_CHARACTER).name
    gestures = [r for r in log if r["type"] == "shape" and r.get("window") == "gesture"]
    assert [r["shape"] for r in gestures] == ORDER
    answer = {r["cause"]: r for r in log if r["type"] == "behavior_start" and r["role"] in ANSWERS}
    creative = [
        g["shape"]
        for g in gestures
        if answer.get(g["seq"], {}).get("technique") in ("mirror", "contrast")
    ]
    print(
        f"{size}: {len(creative)} of 12 answered with a shape ({', '.join(creative)}),"
        f" {DEFAULT_CHARACTER}, {time.monotonic() - began:.0f} s"
    )
    assert len(creative) >= 9, creative
