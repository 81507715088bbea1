"""The panel at the sizes people use it, in Debian's headless chromium (Playwright).

Phones (320 and 390 px) and a tablet (768 px) with a finger, a 1280×800 screen with a mouse
and with the keyboard alone. Each checks what broke for real users: the page fits the width,
STOP is whole, on screen and works, the events stay in their card, a touch while paused or
after the end says why on the mat (with the button that helps), the robot is a finger-sized
target on a touch screen. Each takes its screenshot (docs/img/ with YOLO_UPDATE_SCREENSHOTS=1).

Nothing here measures wall-clock time: waits are for what the page shows (events, state).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import pytest

from tests.web.web_support import IMG, SimProcess

pytestmark = pytest.mark.browser

WHITE = "#ffffff"


@dataclass(frozen=True)
class Setup:
    name: str
    width: int
    height: int
    hand: str  # "touch", "mouse" or "keyboard"


SETUPS = [
    Setup("phone-320", 320, 640, "touch"),
    Setup("phone-390", 390, 844, "touch"),
    Setup("tablet-768", 768, 1024, "touch"),
    Setup("desktop-mouse", 1280, 800, "mouse"),
    Setup("desktop-keyboard", 1280, 800, "keyboard"),
]


class Hand:
    """The person's hand on the page: a finger (CDP touch events), a mouse, or the keyboard."""

    def __init__(self, page: Any, setup: Setup, cdp: Any) -> None:
        self.page, self.setup, self.cdp = page, setup, cdp
        self.at = (0.0, 0.0)

    def _touch(self, kind: str, x: float, y: float) -> None:
        points = [] if kind == "touchEnd" else [{"x": x, "y": y}]
        self.cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

    def press_robot(self) -> None:
        self.page.evaluate("window.scrollTo(0, 0)")  # back up to the mat, it comes first
        pos = self.page.evaluate("yolo.robotClientPos()")
        self.at = (pos["x"], pos["y"])
        if self.setup.hand == "touch":
            self._touch("touchStart", *self.at)
        elif self.setup.hand == "mouse":
            self.page.mouse.move(*self.at)
            self.page.mouse.down()
        else:
            tab_to(self.page, "#mat")
            self.page.keyboard.down(" ")

    def drag_right(self, metres: float) -> None:
        """Drag the held robot to the right by about ``metres``."""
        if self.setup.hand == "keyboard":
            for _ in range(round(metres / 0.01)):  # one arrow press: 1 cm
                self.page.keyboard.press("ArrowRight")
            return
        px = metres * float(self.page.evaluate("yolo.scale"))
        x, y = self.at
        for k in range(1, 11):
            nx = x + px * k / 10
            if self.setup.hand == "touch":
                self._touch("touchMove", nx, y)
            else:
                self.page.mouse.move(nx, y)
            self.page.wait_for_timeout(15)
        self.at = (x + px, y)

    def let_go(self) -> None:
        if self.setup.hand == "touch":
            self._touch("touchEnd", *self.at)
        elif self.setup.hand == "mouse":
            self.page.mouse.up()
        else:
            self.page.keyboard.up(" ")

    def use(self, selector: str) -> None:
        """Press a button the way this person does."""
        if self.setup.hand == "touch":
            self.page.locator(selector).tap()
        elif self.setup.hand == "mouse":
            self.page.locator(selector).click()
        else:
            tab_to(self.page, selector)
            self.page.keyboard.press("Enter")


def tab_to(page: Any, selector: str, limit: int = 80) -> int:
    """Press Tab until ``selector`` has the focus; how many presses it took."""
    for n in range(limit):
        if page.evaluate("s => document.activeElement === document.querySelector(s)", selector):
            return n
        page.keyboard.press("Tab")
    raise AssertionError(f"Tab never reached {selector} in {limit} presses")


def rect(page: Any, selector: str) -> dict[str, float]:
    r: dict[str, float] = page.evaluate(
        "s => { const r = document.querySelector(s).getBoundingClientRect();"
        " return {left: r.left, right: r.right, top: r.top, bottom: r.bottom,"
        " width: r.width, height: r.height}; }",
        selector,
    )
    return r


def inside(inner: dict[str, float], outer: dict[str, float], slack: float = 0.5) -> bool:
    return (
        inner["left"] >= outer["left"] - slack
        and inner["right"] <= outer["right"] + slack
        and inner["top"] >= outer["top"] - slack
        and inner["bottom"] <= outer["bottom"] + slack
    )


def viewport(page: Any) -> dict[str, float]:
    w, h = page.evaluate("[innerWidth, innerHeight]")
    return {"left": 0.0, "top": 0.0, "right": float(w), "bottom": float(h)}


def assert_fits_the_width(page: Any) -> None:
    scroll, width = page.evaluate("[document.documentElement.scrollWidth, innerWidth]")
    assert scroll <= width, f"the page scrolls sideways: {scroll} px on a {width} px screen"
    wide = page.evaluate(
        """() => [...document.querySelectorAll('body *')]
            .filter(e => e.getClientRects().length
                         && e.getBoundingClientRect().right > innerWidth + 0.5)
            .map(e => (e.id || e.className || e.tagName) + ':'
                      + Math.round(e.getBoundingClientRect().right))"""
    )
    assert wide == [], f"drawn past the right edge: {wide}"


def assert_stop_whole_and_on_top(page: Any) -> None:
    stop = rect(page, "#stop")
    assert inside(stop, viewport(page)), f"STOP is not wholly on screen: {stop}"
    assert stop["width"] >= 44 and stop["height"] >= 44, stop
    hit = page.evaluate(
        "([x, y]) => document.elementFromPoint(x, y) === document.getElementById('stop')",
        [(stop["left"] + stop["right"]) / 2, (stop["top"] + stop["bottom"]) / 2],
    )
    assert hit, "something covers STOP"


def assert_message_clear_of_the_robot(page: Any) -> None:
    """The finger is still on the robot: the message (and its button) must not be there."""
    pos = page.evaluate("yolo.robotClientPos()")
    m = rect(page, "#mat-message")
    grab = max(pos["radius"] * 1.3, 30)
    assert pos["y"] + grab <= m["top"] or pos["y"] - grab >= m["bottom"], (pos, m)


def status_is(page: Any, text: str, timeout: float = 5000) -> None:
    page.wait_for_function(
        "t => document.getElementById('status').textContent === t", arg=text, timeout=timeout
    )


@pytest.fixture
def fresh(sim: SimProcess) -> SimProcess:
    """A new session of Exuberant at 1×, not paused."""
    for msg in ({"type": "pause", "paused": False}, {"type": "speed", "value": 1}):
        assert sim.command(**msg)["type"] == "ok"
    assert sim.command(type="character", name="exuberant")["type"] == "ok"
    return sim


@pytest.fixture(params=SETUPS, ids=[s.name for s in SETUPS])
def person(request: pytest.FixtureRequest, browser: Any, fresh: SimProcess) -> Iterator[Hand]:
    setup: Setup = request.param
    touch = setup.hand == "touch"
    context = browser.new_context(
        viewport={"width": setup.width, "height": setup.height},
        has_touch=touch,
        is_mobile=touch,
        device_scale_factor=1,
        bypass_csp=True,
    )
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(fresh.url)
    page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    page.wait_for_selector("#conn.on")
    yield Hand(page, setup, context.new_cdp_session(page))
    context.close()
    assert errors == []


def test_the_panel_works_at_this_size_with_this_hand(person: Hand, sim: SimProcess) -> None:
    page, setup = person.page, person.setup
    assert_fits_the_width(page)
    assert_stop_whole_and_on_top(page)
    mat = rect(page, "#mat-box")
    if setup.hand == "touch":
        # the robot is a finger-sized target, and the mat comes first, full width
        diameter = 2 * float(page.evaluate("yolo.robotClientPos().radius"))
        assert diameter >= 44, f"the robot is {diameter:.1f} px across on a touch screen"
        assert mat["width"] >= setup.width - 1
        assert mat["bottom"] <= rect(page, "#story")["top"]
    # the hint speaks of this hand: fingers on a touch screen, not Space and arrow keys
    words = page.text_content("#hint") or ""
    if setup.hand == "touch":
        assert "finger" in words and "Space" not in words and "arrow" not in words, words
    else:
        assert "Space" in words and "finger" not in words, words
    # the hint under the mat never overlaps the scale bar
    hint, bar = rect(page, "#hint"), page.evaluate("yolo.scaleBarRect()")
    assert hint["top"] >= bar["bottom"] or hint["bottom"] <= bar["top"], (hint, bar)

    # fill the events list (Wizard-of-Oz plays): 50 log records and more, in the
    # researcher view (the families' view folds these repeats), stay inside their card
    for _ in range(26):
        assert sim.command(type="play", behavior="hello")["type"] == "ok"
    page.check("#researcher")
    page.wait_for_function("document.querySelectorAll('#events li').length >= 50")
    assert inside(rect(page, "#events"), rect(page, "#log-card"))
    page.uncheck("#researcher")
    if setup.width >= 1280:  # the researcher's controls and the events need no scrolling
        for sel in ("#play", "#behavior-select", "#download", "#study summary", "#log-card"):
            assert inside(rect(page, sel), viewport(page)), f"{sel} is below the fold"

    # touch, drag and let go: held, white, the robot moves, a child-coloured trail
    person.press_robot()
    page.wait_for_function("document.documentElement.dataset.light === '#ffffff'")
    page.wait_for_selector("#mat-box[data-held='true']")
    assert page.text_content("#status") == "Held"
    held_hint = page.text_content("#hint") or ""
    assert "Holding the robot" in held_hint
    assert ("finger" in held_hint) == (setup.hand == "touch"), held_hint
    person.drag_right(0.1)
    page.wait_for_function("yolo.state.robot.x > 0.07")
    assert page.evaluate("yolo.trail.some(p => p[3] === 1)"), "no point of the trail by hand"
    assert page.text_content("#behavior-name") == "Being held: it glows while you hold it"

    # The puppeteer's "instant" blink is black for the last 10 % of each second (spec
    # §3): take the picture in the white part, as a person looking at it would see it.
    page.wait_for_function("document.documentElement.dataset.light === '#ffffff'")
    IMG.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMG / f"web-{setup.name}.png"))
    person.let_go()
    page.wait_for_selector("#mat-box[data-held='false']")

    # a touch while paused says why, on the mat, with Resume
    person.use("#pause")
    page.wait_for_function("yolo.state.paused === true")
    status_is(page, "Paused")
    person.press_robot()
    page.wait_for_selector("#mat-message:not([hidden])")
    assert "Paused" in (page.text_content("#mat-message-text") or "")
    assert_message_clear_of_the_robot(page)
    assert page.text_content("#mat-action") == "Resume"
    assert page.text_content("#touched") == "no"
    person.let_go()
    person.use("#mat-action")
    page.wait_for_function("yolo.state.paused === false")
    page.wait_for_selector("#mat-message", state="hidden")

    # STOP stops the moving robot, whole and on screen even after scrolling to the bottom
    assert sim.command(type="play", behavior="social.0")["type"] == "ok"
    page.wait_for_function("yolo.state.wheels.some(w => w !== 0)")
    page.evaluate("window.scrollTo(0, document.body.scrollHeight)")
    assert_stop_whole_and_on_top(page)
    person.use("#stop")
    status_is(page, "Stopped")
    assert page.get_attribute("#status", "title") == "ended: panel_stop"
    assert page.evaluate("yolo.state.wheels") == [0, 0, 0]
    assert sim.wait_status("ended")["end_reason"] == "panel_stop"
    page.evaluate("window.scrollTo(0, 0)")

    # a touch after the end: the message and a Start button on the mat, where the finger is
    person.press_robot()
    page.wait_for_selector("#mat-message:not([hidden])")
    # one name for the action: the mat's message, its button, the hint and Controls
    start = page.text_content("#start")
    assert start == "Start a new story"
    assert start in (page.text_content("#mat-message-text") or "")
    assert page.text_content("#mat-action") == start
    assert inside(rect(page, "#mat-message"), rect(page, "#mat-box"))
    assert_message_clear_of_the_robot(page)
    assert inside(rect(page, "#mat-action"), viewport(page))
    assert f"press “{start}”" in (page.text_content("#hint") or "")
    person.let_go()
    if setup.name == "phone-390":
        page.screenshot(path=str(IMG / "web-phone-after-the-end.png"))
    person.use("#mat-action")
    status_is(page, "Waiting for a touch")
    page.wait_for_selector("#mat-message", state="hidden")
    assert_fits_the_width(page)


def test_stop_has_a_focus_ring_that_shows_on_the_dark_header(page: Any) -> None:
    tab_to(page, "#stop")
    ring = page.evaluate(
        "() => { const s = getComputedStyle(document.getElementById('stop'));"
        " return [s.outlineStyle, s.outlineWidth, s.outlineColor,"
        " document.getElementById('stop').matches(':focus-visible')]; }"
    )
    assert ring == ["solid", "4px", "rgb(255, 210, 63)", True]  # yellow on #2b2540


def test_plain_words_with_the_log_names_kept_for_researchers(page: Any, sim: SimProcess) -> None:
    status_is(page, "Waiting for a touch")
    assert page.text_content("#phase") == "not begun yet"
    page.select_option("#behavior-select", "social.0")
    page.click("#play")
    page.wait_for_function("yolo.state.behavior && yolo.state.behavior.role === 'manual'")
    assert page.text_content("#behavior-name") == "Playing the behaviour you chose (Wizard of Oz)"
    assert (page.get_attribute("#behavior-name", "title") or "").startswith("social")
    assert page.is_hidden("#behavior-why")
    page.check("#researcher")  # the researcher view shows the log's names
    assert page.is_visible("#behavior-why")
    assert "(Wizard of Oz)" in (page.text_content("#behavior-why") or "")
    assert page.is_visible("#optical")
    # a long technical name wraps inside its card
    page.evaluate(
        "() => { const e = document.getElementById('behavior-why');"
        " e.textContent = 'creativity.falling_action.forward_and_back'.repeat(4); }"
    )
    assert inside(rect(page, "#behavior-why"), rect(page, "#now"))
    page.uncheck("#researcher")


def test_the_trail_has_two_colours_fades_and_can_be_cleared(page: Any) -> None:
    x, y = page.evaluate("[yolo.robotClientPos().x, yolo.robotClientPos().y]")
    page.mouse.move(x, y)
    page.mouse.down()
    page.wait_for_function("yolo.state.held")
    scale = float(page.evaluate("yolo.scale"))
    for k in range(1, 31):
        page.mouse.move(x, y - k * 0.01 * scale)  # 30 cm up the mat
        page.wait_for_timeout(10)
    page.wait_for_function("yolo.state.robot.y > 0.25")
    page.mouse.up()
    page.wait_for_function("!yolo.state.held")
    page.wait_for_timeout(100)  # a few animation frames (what is drawn, not how fast)
    # 5 cm up the drag, away from the robot and its glow, the canvas shows the child's colour
    box = rect(page, "#mat")
    pixel = page.evaluate(
        "([x, y]) => Array.from(document.getElementById('mat').getContext('2d')"
        ".getImageData(Math.round(x), Math.round(y), 1, 1).data)",
        [x - box["left"], y - 0.05 * scale - box["top"]],
    )
    r, g, b, _ = pixel
    assert r > 180 and g < 130 and b < 90, f"not the child's orange: {pixel}"
    page.select_option("#behavior-select", "social.0")
    page.click("#play")  # the robot drives on its own: points of the other colour
    page.wait_for_function(
        "yolo.trail.some(p => p[3] === 0 && Math.hypot(p[0], p[1] - 0.3) > 0.02)"
    )
    # newer points are drawn stronger than old ones (alpha by age in session seconds)
    assert page.evaluate("[yolo.trailAlpha(0), yolo.trailAlpha(30), yolo.trailAlpha(600)]") == [
        1,
        0.5,
        0.15,
    ]
    page.click("#clear-trail")
    assert not page.evaluate("yolo.trail.some(p => p[3] === 1)")


def test_a_fixed_study_code_clears_the_error_and_says_what_was_applied(
    browser: Any, fresh: SimProcess
) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 800}, bypass_csp=True)
    try:
        page = context.new_page()
        page.goto(fresh.url)
        page.wait_for_function("window.yolo && yolo.config && yolo.state")
        page.click("#study summary")
        page.fill("#participant", "Emma")
        page.click("#study-apply")
        page.wait_for_selector("#study-error:not([hidden])")
        assert "may be a name" in (page.text_content("#study-error") or "")
        page.fill("#participant", "P33")
        page.fill("#condition", "mirror-first")
        page.click("#study-apply")
        page.wait_for_selector("#study-ok:not([hidden])")
        assert page.is_hidden("#study-error")
        assert page.text_content("#study-ok") == (
            "Codes set (participant P33, condition mirror-first): a new story started with them."
        )
        page.wait_for_function(
            "document.getElementById('study-summary').textContent === 'P33 · mirror-first'"
        )
    finally:
        context.close()
        # the shared sim goes back to no codes for the other tests
        assert (
            fresh.command(
                type="study", participant="", condition="", consent_date="", assent="", age=""
            )["type"]
            == "ok"
        )


def test_the_real_robots_panel_on_a_phone(browser: Any) -> None:
    """``run --panel`` on a phone: no hand on the page (a press on the drawn robot says to
    touch the real one), no speed controls, and STOP whole and working."""
    from tests.web.web_support import LiveServer
    from yolo_robot.body.fake import FakeBody
    from yolo_robot.web.controller import PanelController

    body = FakeBody()
    controller = PanelController("exuberant", make_body=lambda: body, seed=2)
    controller.start()
    server = LiveServer(controller)
    context = browser.new_context(
        viewport={"width": 390, "height": 844}, has_touch=True, is_mobile=True, bypass_csp=True
    )
    try:
        page = context.new_page()
        page.goto(server.url)
        page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
        assert_fits_the_width(page)
        assert_stop_whole_and_on_top(page)
        assert page.is_hidden("#time-controls") and page.is_hidden("#hint")
        assert page.is_hidden("#clear-trail") and page.is_hidden("#legend")
        assert page.is_visible("#optical")  # the real sensor's counts, for the maker
        pos = page.evaluate("yolo.robotClientPos()")
        page.touchscreen.tap(pos["x"], pos["y"])
        page.wait_for_selector("#mat-message:not([hidden])")
        assert "touch the robot itself" in (page.text_content("#mat-message-text") or "")
        assert page.is_hidden("#mat-action")
        body.touch.touched = True  # the child touches the real robot: the page shows it
        status_is(page, "Held")
        body.touch.touched = False
        page.locator("#stop").tap()
        status_is(page, "Stopped")
        assert controller.wait_ended() and body.wheels.command.is_stopped
    finally:
        context.close()
        server.close()


def test_every_stop_signal_has_plain_words_in_the_panel() -> None:
    """A session stopped by any signal the engine catches reads "Stopped ...", not "Ended"."""
    import re
    from importlib import resources

    from yolo_robot.session import ASKED_TO_STOP, STOP_SIGNALS

    words = (resources.files("yolo_robot.web") / "static" / "words.js").read_text("utf-8")
    block = words[words.index("const ENDED = {") : words.index("};", words.index("const ENDED"))]
    ended = dict(re.findall(r'(\w+): "([^"]*)"', block))
    reasons = {s.name.lower() for s in STOP_SIGNALS} | ASKED_TO_STOP
    assert {r: ended.get(r, "")[:7] for r in reasons} == dict.fromkeys(reasons, "Stopped")
