"""End to end in Debian's headless chromium (Playwright for Python): the page as a child uses it.

The README's screenshots come from here: written into docs/img/ only with
YOLO_UPDATE_SCREENSHOTS=1 (`make screenshots`), otherwise into a temporary folder.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.web.web_support import IMG, SimProcess

pytestmark = pytest.mark.browser

WHITE = "#ffffff"
TOUCHES = 10


def robot(page: Any) -> tuple[float, float]:
    pos = page.evaluate("yolo.robotClientPos()")
    return pos["x"], pos["y"]


def light_is(page: Any, colour: str, timeout: float = 2000) -> None:
    page.wait_for_function(
        "c => document.documentElement.dataset.light === c", arg=colour, timeout=timeout
    )


def role_is(page: Any, roles: tuple[str, ...], timeout: float = 5000) -> str:
    page.wait_for_function(
        "roles => roles.includes(document.getElementById('behavior-name').dataset.role)",
        arg=list(roles),
        timeout=timeout,
    )
    return str(page.get_attribute("#behavior-name", "data-role"))


def zigzag(page: Any, strokes: int = 8, step_ms: int = 10) -> None:
    """Drag the held robot in a zig-zag, as a child drawing spikes."""
    x, y = robot(page)
    for i in range(strokes):
        tx, ty = x + 50, y + (80 if i % 2 == 0 else -80)
        for k in range(1, 9):
            page.mouse.move(x + (tx - x) * k / 8, y + (ty - y) * k / 8)
            page.wait_for_timeout(step_ms)
        x, y = tx, ty


def test_page_loads_and_shows_the_robot(page: Any) -> None:
    assert page.title().startswith("YOLO")
    assert page.text_content("#character-name") == "Exuberant"
    assert page.text_content("#conn") == "connected"
    box = page.locator("#mat").bounding_box()
    pos = page.evaluate("yolo.robotClientPos()")
    assert box["x"] < pos["x"] < box["x"] + box["width"]
    assert box["y"] < pos["y"] < box["y"] + box["height"]
    # big enough to read across a table, and to scale: 12 cm across at the page's scale
    scale = float(page.evaluate("yolo.scale"))
    assert pos["radius"] * 2 >= 40
    assert pos["radius"] * 2 == pytest.approx(0.12 * scale)
    assert page.is_visible("#stop")


def test_holding_the_robot_turns_it_white_and_letting_go_ends_it(page: Any) -> None:
    """Pointer down on the robot → the page shows the white puppeteer light; up → not.

    Ten touches, each delay (in page time) printed. How fast is a timing target, measured
    by benchmarks/web_panel.py (median, p90, max), never asserted here: on a shared machine
    a touch now and then lands while another job has the CPU.
    """
    delays: list[float] = []
    for _ in range(TOUCHES):
        x, y = robot(page)
        page.mouse.move(x, y)
        page.mouse.down()
        light_is(page, WHITE)
        delays.append(float(page.evaluate("yolo.whiteAt - yolo.touchDownAt")))
        assert page.text_content("#touched") == "yes"
        page.mouse.up()
        page.wait_for_function("document.getElementById('touched').textContent === 'no'")
        page.wait_for_function("document.documentElement.dataset.light !== '#ffffff'")
    print("touch → white (ms):", ", ".join(f"{d:.1f}" for d in delays))
    assert len(delays) == TOUCHES and all(d >= 0 for d in delays)


MAT_BOX = (
    "(() => { const r = document.getElementById('mat').getBoundingClientRect();"
    " return {left: r.left, top: r.top, right: r.right, bottom: r.bottom}; })()"
)
TWO_FRAMES = "new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"


def test_the_held_robot_stays_in_view_when_dragged_past_the_edge(page: Any) -> None:
    """Dragged 300 px beyond the mat's right edge (the pointer off the mat), the robot and
    its HELD tag are still drawn inside the mat while it is held, not only after release."""
    box = page.evaluate(MAT_BOX)
    x, y = robot(page)
    start, scale = page.evaluate("yolo.state.robot.x"), page.evaluate("yolo.scale")
    page.mouse.move(x, y)
    page.mouse.down()
    page.wait_for_function("yolo.state.held")
    far = box["right"] - x + 300
    for k in range(1, 31):
        page.mouse.move(x + far * k / 30, y)
    page.wait_for_function(
        "([x0, d]) => yolo.state.held && yolo.state.robot.x - x0 > d",
        arg=[start, 0.8 * far / scale],
    )
    page.evaluate(TWO_FRAMES)  # drawn since that state came
    pos = page.evaluate("yolo.robotClientPos()")
    radius = pos["radius"]
    page.screenshot(path=str(IMG / "held-at-the-edge.png"))
    assert page.evaluate("yolo.holding")
    assert box["left"] + radius <= pos["x"] <= box["right"] - radius, (pos, box)
    assert box["top"] <= pos["y"] - radius - 34 and pos["y"] + radius <= box["bottom"], (pos, box)
    page.mouse.up()
    page.wait_for_function("!yolo.state.held")


def held_zigzag(page: Any) -> None:
    """Press the robot, draw a zig-zag with it at a child's pace, let go."""
    x, y = robot(page)
    page.mouse.move(x, y)
    page.mouse.down()
    page.wait_for_function("document.getElementById('touched').textContent === 'yes'")
    zigzag(page, strokes=4, step_ms=40)
    page.mouse.up()


def test_zigzag_while_held_gets_a_creativity_response(page: Any) -> None:
    """Neutral has no social behaviours, so the answer to a recognised zig-zag can only be
    a creativity response: the one thing the page must show here."""
    page.select_option("#character-select", "neutral")
    page.wait_for_function("document.getElementById('character-name').textContent === 'Neutral'")
    # Drawn at 1× so the recogniser's windows (3 s of story time) see the gesture as a
    # child makes it; then 10× so the hello and the answer come quickly.
    held_zigzag(page)
    page.click("button.speed[data-speed='10']")
    page.wait_for_selector("button.speed[data-speed='10'][aria-pressed='true']")
    # the first touch is greeted (hello); then the answer to the zig-zag comes
    # plain words for a parent, the log's name kept in the tooltip (read in the same frame
    # as the role: at 10x the answer may be over by the next call)
    doing, title = page.wait_for_function(
        "() => { const e = document.getElementById('behavior-name');"
        " return e.dataset.role === 'creativity' ? [e.textContent, e.title] : null; }",
        timeout=15000,
    ).json_value()
    assert doing.startswith("Answering your ") and " with " in doing, doing
    assert "creativity" in title, title
    assert page.evaluate("yolo.trail.length") > 20
    events = page.locator("#events li").all_text_contents()
    assert any("You let go of YOLO after " in e for e in events), events
    assert any("hello" in e for e in events), events
    assert any(e.endswith("YOLO mirrored your zig-zag") for e in events), events
    page.check("#researcher")  # the log's own lines
    events = page.locator("#events li").all_text_contents()
    assert any("release after" in e for e in events)
    assert any("creativity" in e and "mirror of" in e for e in events), events[-10:]
    page.uncheck("#researcher")
    page.wait_for_function("document.getElementById('shape').textContent !== 'none yet'")
    assert page.text_content("#confidence") != "—"


def test_switching_character(page: Any) -> None:
    page.select_option("#character-select", "mickey")
    page.wait_for_function("document.getElementById('character-name').textContent === 'Mickey'")
    page.wait_for_function("[...document.querySelectorAll('#behavior-select option')].length > 3")
    x, y = robot(page)
    page.mouse.move(x, y)
    page.mouse.down()
    light_is(page, "#ff0000")  # Mickey's puppeteer is red
    page.mouse.up()


def test_bad_upload_shows_its_error_and_changes_nothing(page: Any) -> None:
    bad = b'name = "Broken"\n[general.hello]\nmove = { shape = "loop", speed = 500 }\n'
    page.set_input_files(
        "#upload", files=[{"name": "broken.toml", "mimeType": "text/plain", "buffer": bad}]
    )
    page.wait_for_selector("#upload-error:not([hidden])")
    text = page.text_content("#upload-error") or ""
    assert "broken.toml:" in text and "'loop' is not one of" in text
    assert page.text_content("#character-name") == "Exuberant"
    page.screenshot(path=str(IMG / "web-upload-error.png"), clip=_controls_clip(page))


def _controls_clip(page: Any) -> dict[str, float]:
    box = page.locator("#controls").bounding_box()
    return {"x": box["x"], "y": box["y"], "width": box["width"], "height": box["height"]}


def test_stop_stops_a_moving_robot(page: Any, sim: SimProcess) -> None:
    page.select_option("#behavior-select", "social.0")
    page.click("#play")
    page.wait_for_function("yolo.state.wheels.some(w => w !== 0)")
    page.click("#stop")
    page.wait_for_function("document.getElementById('status').textContent === 'Stopped'")
    assert page.get_attribute("#status", "title") == "ended: panel_stop"
    assert page.evaluate("yolo.state.wheels") == [0, 0, 0]
    light_is(page, "#000000")
    assert sim.wait_status("ended")["end_reason"] == "panel_stop"
    page.click("#start")
    page.wait_for_selector("#status[data-status='running']")


def test_page_works_under_its_own_content_security_policy(browser: Any, sim: SimProcess) -> None:
    """The other tests bypass the CSP (Playwright evaluates strings); this one does not."""
    assert sim.command(type="character", name="exuberant")["type"] == "ok"
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    try:
        p = context.new_page()
        messages: list[str] = []
        p.on("console", lambda m: messages.append(m.text))
        p.on("pageerror", lambda e: messages.append(str(e)))
        p.goto(sim.url)
        p.wait_for_selector("#conn.on")
        p.wait_for_selector("#status[data-status='running']", timeout=5000)
        p.wait_for_selector("#behavior-select option", state="attached", timeout=5000)
        assert not [m for m in messages if "Content Security Policy" in m or "Error" in m]
    finally:
        context.close()


def test_a_finger_works_like_a_mouse(browser: Any, sim: SimProcess) -> None:
    """Tablets: a touch screen's press, drag and lift reach the robot as pointer events."""
    assert sim.command(type="character", name="exuberant")["type"] == "ok"
    context = browser.new_context(
        viewport={"width": 1024, "height": 768}, has_touch=True, bypass_csp=True
    )
    try:
        p = context.new_page()
        p.goto(sim.url)
        p.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
        cdp = context.new_cdp_session(p)
        x, y = robot(p)

        def touch(kind: str, px: float, py: float) -> None:
            points = [] if kind == "touchEnd" else [{"x": px, "y": py}]
            cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

        touch("touchStart", x, y)
        light_is(p, WHITE)
        for k in range(1, 21):
            touch("touchMove", x + 4 * k, y)
            p.wait_for_timeout(10)
        p.wait_for_function("yolo.state.robot.x > 0.1")
        touch("touchEnd", x + 80, y)
        p.wait_for_function("document.getElementById('touched').textContent === 'no'")
    finally:
        context.close()


def test_study_codes_in_the_page(
    browser: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The participant field refuses what may be a name, and sets a code for the session."""
    from tests.web.web_support import LiveServer
    from yolo_robot.web.controller import PanelController

    monkeypatch.chdir(tmp_path)  # a participant's logs go to ./logs/<participant>/
    controller = PanelController("hello-world", seed=2)
    controller.start()
    server = LiveServer(controller)
    context = browser.new_context(viewport={"width": 1280, "height": 900}, bypass_csp=True)
    try:
        page = context.new_page()
        page.goto(server.url)
        page.wait_for_function("window.yolo && yolo.config && yolo.state")
        page.click("#study summary")  # the study form is folded away until asked for
        page.fill("#participant", "Emma")
        page.click("#study-apply")
        page.wait_for_selector("#study-error:not([hidden])")
        assert "may be a name" in (page.text_content("#study-error") or "")
        assert controller.study is None
        page.fill("#participant", "P21")
        page.fill("#condition", "contrast-first")
        page.fill("#consent-date", "2026-05-01")
        page.select_option("#assent", "yes")
        page.fill("#age", "7")
        page.click("#study-apply")
        page.wait_for_function("yolo.config.study && yolo.config.study.participant_id === 'P21'")
        assert page.input_value("#condition") == "contrast-first"
        assert (page.input_value("#consent-date"), page.input_value("#age")) == ("2026-05-01", "7")
        assert controller.study is not None and controller.study.participant_id == "P21"
        assert (controller.study.consent_date, controller.study.assent) == ("2026-05-01", "yes")
        assert controller.study.age == "7"
    finally:
        context.close()
        server.close()
        controller.shutdown()
    assert list((tmp_path / "logs" / "P21").glob("P21_*.jsonl"))
