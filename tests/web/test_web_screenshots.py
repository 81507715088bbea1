"""The README's and docs' pictures of the panel, taken from a real drawn gesture.

A zig-zag drawn on the default character's mat by mouse at 1280x800 and by finger on a
390x844 phone: the robot held half way through it, the answer just after the release, and
the story playing on once the answer is over. Written into docs/img/ only with
YOLO_UPDATE_SCREENSHOTS=1 (``make screenshots``), otherwise into a temporary folder; what
each shows is checked here, so that the captions in README.md and docs/web.md stay true.
"""

from __future__ import annotations

from typing import Any

import pytest

from tests.web.gestures import draw, finger_hand, mouse_hand
from tests.web.web_support import IMG, SimProcess, open_page
from yolo_robot.apps.options import DEFAULT_CHARACTER

pytestmark = pytest.mark.browser

SETUPS = {"desktop": ("web-desktop", mouse_hand, 220), "phone": ("web-phone", finger_hand, 150)}


def doing(page: Any) -> str:
    return str(page.text_content("#behavior-name"))


@pytest.mark.parametrize("size", list(SETUPS))
def test_pictures_of_a_zigzag_held_answered_and_playing_on(
    browser: Any, sim: SimProcess, size: str
) -> None:
    name, hand, px = SETUPS[size]
    page = open_page(browser, sim, size, character=DEFAULT_CHARACTER)
    IMG.mkdir(parents=True, exist_ok=True)
    try:

        def held() -> None:
            # in the white part of the puppeteer's blink, as a person sees it
            page.wait_for_function("document.documentElement.dataset.light === '#ffffff'")
            page.wait_for_function("yolo.trail.filter(p => p[3] === 1).length > 10")
            assert page.text_content("#status") == "Held"
            assert doing(page) == "Being held: it glows while you hold it"
            page.screenshot(path=str(IMG / f"{name}-held.png"))

        # Drawn until one is answered with a shape (a friendly move may answer first: the
        # seed is fixed, so it is the same try on every run); each try retakes "held".
        for _ in range(4):
            got = draw(page, "spikes", *hand(page), px=px, seconds=3.0, midway=held)
            assert got["shape"] == "spikes", got
            role = page.wait_for_function(
                "([t, roles]) => { const e = yolo.events.find(e => e.type === 'behavior_start'"
                " && roles.includes(e.role) && e.t >= t); return e && e.role; }",
                arg=[got["t"], ["social", "creativity"]],
                timeout=15000,
            ).json_value()
            if role == "creativity":
                break
        else:
            raise AssertionError("four zig-zags, no answer with a shape")
        # the answer: a mirror or contrast of the zig-zag, the robot driving it (blue)
        page.wait_for_function(  # a third of the way: the robot's own path (blue) shows,
            # in its light if it has one then
            "(() => { const b = yolo.state.behavior;"
            " return b && b.role === 'creativity' && b.elapsed >= 0.3 * b.seconds"
            " && (yolo.lampRgb() !== null || b.elapsed >= 0.6 * b.seconds); })()",
            timeout=15000,
        )
        assert "zig-zag" in doing(page), doing(page)
        assert page.text_content("#shape") == "zig-zag"
        page.screenshot(path=str(IMG / f"{name}-answered.png"))
        # playing on: the answer over, the robot waits in its idle light, the events tell
        page.wait_for_function(
            "document.getElementById('behavior-name').dataset.role === 'idle'"
            " && Math.max(...(yolo.lampRgb() || [0])) >= 200",
            timeout=30000,
        )
        assert page.text_content("#status") == "Playing"
        page.screenshot(path=str(IMG / f"{name}-playing.png"))
    finally:
        page.context.close()
