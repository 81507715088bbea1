"""The panel a family sees in its first five minutes (issue 24), in headless chromium.

The events card speaks plain words (the log's records only in the researcher view), the
robot is a toy whose light reads as light at a size that reads across a table, a bad
upload leaves the events on screen, and a page at rest draws nothing. Waits are for what
the page shows; nothing measures how fast (benchmarks/page_cpu.py prints the CPU).
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from typing import Any

import pytest

from tests.web.web_support import SIZES, SimProcess, open_page

pytestmark = pytest.mark.browser

ARRAY = re.compile(r"\[|\d+, \d+|\w=")  # a list, a run of numbers, a key=value of the log


@pytest.fixture(params=list(SIZES))
def sized(request: pytest.FixtureRequest, browser: Any, sim: SimProcess) -> Iterator[Any]:
    page = open_page(browser, sim, request.param)
    yield page
    page.context.close()


@pytest.fixture
def desk(browser: Any, sim: SimProcess) -> Iterator[Any]:
    page = open_page(browser, sim, "desktop")
    yield page
    page.context.close()


TWO_FRAMES = "new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"


def pixel(page: Any, dx: float = 0.0, dy: float = 0.0) -> list[int]:
    """The mat's colour at ``(dx, dy)`` px from the robot's centre, as drawn."""
    page.evaluate(TWO_FRAMES)
    rgb: list[int] = page.evaluate(
        """([dx, dy]) => {
            const c = document.getElementById('mat'), r = c.getBoundingClientRect();
            const p = yolo.robotClientPos(), k = c.width / r.width;
            const d = c.getContext('2d').getImageData(
                Math.round((p.x - r.left + dx) * k), Math.round((p.y - r.top + dy) * k), 1, 1);
            return [d.data[0], d.data[1], d.data[2]]; }""",
        [dx, dy],
    )
    return rgb


def lit(
    page: Any, sim: SimProcess, behaviour: str, hue: list[float], above: int
) -> tuple[dict[str, Any], list[int]]:
    """Play ``behaviour`` (Wizard of Oz); the light the canvas drew once it has the ``hue``
    (its channels over the strongest) and its LED's strongest channel is above ``above``
    (0-255), and the colour drawn then at the robot's centre."""
    assert sim.command(type="play", behavior=behaviour)["type"] == "ok"
    got: list[Any] = page.wait_for_function(
        """([hue, min]) => {
            const L = yolo.drawnLight;
            if (!L) return null;
            const rgb = (hex) => [1, 3, 5].map(i => parseInt(hex.slice(i, i + 2), 16));
            const c0 = rgb(L.color), top = Math.max(...c0);
            if (!(top > 0) || c0.some((v, i) => Math.abs(v / top - hue[i]) > 0.02)) return null;
            if (!(Math.max(...rgb(L.emitted)) > min)) return null;
            const c = document.getElementById('mat'), r = c.getBoundingClientRect();
            const p = yolo.robotClientPos(), k = c.width / r.width;
            const d = c.getContext('2d').getImageData(
                Math.round((p.x - r.left) * k), Math.round((p.y - r.top) * k), 1, 1);
            return [L, [d.data[0], d.data[1], d.data[2]]]; }""",
        arg=[hue, above],
        timeout=10000,
    ).json_value()
    return got[0], got[1]


def test_the_robot_reads_across_a_table_and_its_light_looks_like_light(
    sized: Any, sim: SimProcess
) -> None:
    page = sized
    pos = page.evaluate("yolo.robotClientPos()")
    scale, bar = page.evaluate("[yolo.scale, yolo.scaleBar()]")
    diameter = page.evaluate("yolo.config.robot_diameter")
    assert 2 * pos["radius"] >= 40, f"the robot is {2 * pos['radius']:.1f} px across"
    # one scale: the robot and the scale bar both true to it
    assert 2 * pos["radius"] == pytest.approx(diameter * scale)
    assert bar["px"] == pytest.approx(bar["metres"] * scale)
    # its front: the yellow nose, facing up before it has moved
    assert pixel(page, 0, -1.05 * pos["radius"]) == [255, 210, 63]
    # Exuberant's hello is white at medium brightness: at under half power its dome is
    # white, not grey
    white, rgb = lit(page, sim, "hello", [1, 1, 1], 100)
    assert white["emitted"] <= "#808080", white
    assert min(rgb) >= 235, (white, rgb)
    # and its idle purple (0.5, 0, 0.5) reads purple, not black
    purple, (r, g, b) = lit(page, sim, "idle", [1, 0, 1], 100)
    assert purple["emitted"] <= "#808080", purple
    assert r >= 150 and b >= 150 and abs(r - b) <= 10 and g <= 120, (purple, (r, g, b))
    # the glow shows on the mat beside it, in its colour
    r, g, b = pixel(page, 0, 1.6 * pos["radius"])
    assert r > g + 20 and b > g + 20, (r, g, b)


def hold_the_robot(page: Any) -> dict[str, float]:
    """Press the robot with the mouse, until the page shows it held; where it was."""
    pos: dict[str, float] = page.evaluate("yolo.robotClientPos()")
    page.mouse.move(pos["x"], pos["y"])
    page.mouse.down()
    page.wait_for_function("yolo.state.held")
    return pos


def test_the_nose_points_where_the_robot_went(desk: Any) -> None:
    page = desk
    pos = hold_the_robot(page)
    for k in range(1, 11):
        page.mouse.move(pos["x"] + 6 * k, pos["y"])
        page.wait_for_timeout(20)
    page.wait_for_function("yolo.state.robot.x > 0.1")
    rad = pos["radius"]
    assert page.evaluate("yolo.heading") == pytest.approx(0, abs=0.05)
    assert pixel(page, 1.05 * rad, 0) == [255, 210, 63]
    assert pixel(page, 0, -1.05 * rad) != [255, 210, 63]
    page.mouse.up()


def events_shown(page: Any) -> list[dict[str, Any]]:
    items: list[dict[str, Any]] = page.evaluate(
        "[...document.querySelectorAll('#events li')].map(li => ({text: li.textContent,"
        " words: li.dataset.words || null, type: li.dataset.type}))"
    )
    return items


def test_the_events_card_speaks_plain_words_and_folds_repeats(desk: Any) -> None:
    page = desk
    pos = hold_the_robot(page)
    for k in range(1, 41):  # a zig-zag: a touch's path record has hundreds of numbers
        page.mouse.move(pos["x"] + 4 * k, pos["y"] + (30 if k % 10 < 5 else -30))
        page.wait_for_timeout(40)
    page.mouse.up()
    page.click("button.speed[data-speed='10']")
    # the idle behaviour restarts every 2 s of story time: its lines fold into one
    page.wait_for_function(
        "[...document.querySelectorAll('#events li')].some(li => / ×\\d+$/.test(li.textContent))",
        timeout=20000,
    )
    assert page.evaluate("yolo.events.some(e => e.type === 'path')"), "no path record came"
    shown = events_shown(page)
    assert shown and all(e["words"] for e in shown), shown
    for e in shown:
        assert len(e["words"]) <= 160, e
        assert not ARRAY.search(e["text"]), e
        assert e["type"] != "path", e
    assert any(e["words"].startswith("You drew a zig-zag") for e in shown), shown
    for e in shown:  # a time, the words, and how many times when folded
        assert re.fullmatch(r"\d+:\d\d " + re.escape(e["words"]) + r"( ×\d+)?", e["text"]), e
    # the researcher view: every record as the log writes it, the path's arrays too
    page.check("#researcher")
    raw = events_shown(page)
    assert len(raw) > len(shown)
    assert any(e["type"] == "path" and "dt=[" in e["text"] for e in raw), raw[:5]
    page.uncheck("#researcher")
    assert all(e["words"] for e in events_shown(page))


def test_upload_errors_leave_the_events_card_on_screen(desk: Any) -> None:
    page = desk
    lines = ['name = "Broken"']
    lines += [
        f'[[social.behaviours]]\nmove = {{ shape = "loop{i}", speed = 500 }}' for i in range(30)
    ]
    bad = "\n".join(lines).encode()
    page.set_input_files(
        "#upload", files=[{"name": "broken.toml", "mimeType": "text/plain", "buffer": bad}]
    )
    page.wait_for_selector("#upload-error:not([hidden])")
    error = page.evaluate(
        "(() => { const e = document.getElementById('upload-error');"
        " return [e.scrollHeight, e.clientHeight]; })()"
    )
    assert error[0] > error[1], "the error is short: this test would not show the push"
    card = page.locator("#log-card").bounding_box()
    assert card["y"] >= 0 and card["y"] + card["height"] <= 800, card
    assert card["height"] >= 150, card


def test_a_page_at_rest_draws_nothing(desk: Any, sim: SimProcess) -> None:
    page = desk
    # playing: the idle light changes, the page draws
    assert sim.command(type="play", behavior="idle")["type"] == "ok"
    before = page.evaluate("yolo.draws")
    page.wait_for_function("d => yolo.draws > d + 5", arg=before)
    page.click("#stop")
    page.wait_for_function("yolo.state.status === 'ended'")
    page.wait_for_timeout(300)  # the last frames of the stop
    draws, frames = page.evaluate("[yolo.draws, yolo.frames]")
    page.wait_for_timeout(2000)  # four heartbeats of the server's stream
    assert page.evaluate("yolo.frames") > frames, "no state came: the test shows nothing"
    assert page.evaluate("yolo.draws") == draws, "the stopped page kept drawing"
    # a change draws again: a zoom
    page.click("#zoom-in")
    page.wait_for_function("d => yolo.draws > d", arg=draws)


def test_every_story_of_this_run_is_listed_with_its_whole_log(desk: Any) -> None:
    page = desk
    if not page.evaluate("fetch('api/sessions').then(r => r.ok)"):
        assert page.is_hidden("#sessions")  # an older server: no list, nothing broken
        pytest.skip("this server has no GET /api/sessions (issue 24, the engine's half)")
    before = page.evaluate("document.querySelectorAll('#session-list li').length")
    page.click("#start")  # a new story: the one before is kept, listed with its log
    page.wait_for_function(
        "n => document.querySelectorAll('#session-list li').length > n", arg=before
    )
    page.click("#sessions summary")
    links = page.locator("#session-list a")
    assert page.is_visible("#session-list a")
    older = str(links.nth(1).get_attribute("href"))  # newest first
    text = str(page.evaluate("u => fetch(u).then(r => r.text())", older))
    records = [json.loads(line) for line in text.splitlines() if line.strip()]
    assert records[0]["type"] == "session_start", records[:1]
    assert records[-1]["type"] == "session_end", records[-1:]
    assert records[-1]["reason"] == "restart"
    items = page.locator("#session-list li")
    # the story playing says so: a count fetched when it began would stand still
    assert str(items.nth(0).text_content()).endswith(", playing now")
    n = len(records)
    assert str(items.nth(1).text_content()).endswith(f" ({n} event{'' if n == 1 else 's'})")


def test_a_friendly_answer_says_why_it_was_not_a_shape(desk: Any) -> None:
    page = desk
    hold_the_robot(page)  # a touch that draws nothing: no shape, so a friendly move answers
    page.wait_for_timeout(1500)
    page.mouse.up()
    page.click("button.speed[data-speed='10']")  # the hello first, then the answer
    doing, said = page.wait_for_function(
        "() => { const b = yolo.state.behavior; if (!b || b.role !== 'social') return null;"
        " const e = yolo.events.find(e => e.type === 'behavior_start' && e.id === b.id);"
        " return [document.getElementById('behavior-name').textContent,"
        " e ? (e.words !== undefined ? e.words : null) : null]; }",
        timeout=20000,
    ).json_value()
    assert "friendly move" in doing, doing
    assert said is None or doing == said, (doing, said)  # the server's words, when it sends them
