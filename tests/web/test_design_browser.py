"""The character designer in Debian's headless chromium, as a parent would use it: by
pointer, by keyboard alone, at 390 px; checked by axe-core. Its screenshots (docs/web.md,
docs/tutorial.md) are taken here."""

from __future__ import annotations

import json
import os
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.web.axe_support import axe_violations
from tests.web.test_design_api import cli_run
from tests.web.test_web_browser import held_zigzag
from tests.web.web_support import IMG, SimProcess
from yolo_robot.behaviors import Blink, Move
from yolo_robot.characters import load_character
from yolo_robot.characters.loader import CHARACTERS_DIR_ENV
from yolo_robot.characters.serialize import same_character
from yolo_robot.checks import MAX_STORY_SECONDS
from yolo_robot.color import Color
from yolo_robot.vocab import Shape
from yolo_robot.web.design import load_draft

pytestmark = pytest.mark.browser

RISING = "creativity-rising_action-responses"


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("characters")


@pytest.fixture(scope="module")
def designer_sim(folder: Path) -> Iterator[SimProcess]:
    """A ``yolo-robot sim`` whose characters folder is a fresh one (as a robot's service)."""
    before = os.environ.get(CHARACTERS_DIR_ENV)
    os.environ[CHARACTERS_DIR_ENV] = str(folder)
    try:
        server = SimProcess("--seed", "5", "--character", "neutral")
    finally:
        if before is None:
            os.environ.pop(CHARACTERS_DIR_ENV)
        else:
            os.environ[CHARACTERS_DIR_ENV] = before
    yield server
    server.close()


def _page(browser: Any, url: str, width: int = 1280, height: int = 800) -> Any:
    # bypass_csp: the test's own wait_for_function strings need eval (the page runs under
    # its CSP in test_web_browser.py); accept_downloads: the file is the test's to check
    context = browser.new_context(
        viewport={"width": width, "height": height}, bypass_csp=True, accept_downloads=True
    )
    p = context.new_page()
    errors: list[str] = []
    p.on("pageerror", lambda e: errors.append(str(e)))
    p.errors = errors
    p.goto(url)
    p.wait_for_function("window.designer && designer.started && designer.report")
    return p


@pytest.fixture
def design(browser: Any, designer_sim: SimProcess) -> Iterator[Any]:
    p = _page(browser, designer_sim.url + "design")
    p.evaluate("localStorage.clear()")
    yield p
    assert p.errors == []
    p.context.close()


def checked(page: Any) -> dict[str, Any]:
    """The engine's report on the draft as the form shows it now."""
    page.wait_for_function(
        "designer.report && !designer.checking && designer.checkedSeq === designer.seq"
    )
    report: dict[str, Any] = page.evaluate("designer.report")
    return report


def download(page: Any, tmp_path: Path, *, keyboard: bool = False) -> Path:
    with page.expect_download() as info:
        if keyboard:
            tab_to(page, "#download")
            page.keyboard.press("Enter")
        else:
            page.click("#download")
    path = tmp_path / info.value.suggested_filename
    info.value.save_as(path)
    return path


def tab_to(page: Any, selector: str, limit: int = 800) -> None:
    """Press Tab until ``selector`` has the focus: the way a keyboard user gets there."""
    for _ in range(limit):
        if page.evaluate(
            "s => document.activeElement && document.activeElement.matches(s)", selector
        ):
            return
        page.keyboard.press("Tab")
    raise AssertionError(f"Tab never reached {selector}")


def assert_form_is_the_file(page: Any, path: Path) -> None:
    """The file loads to exactly the character the form shows: the same as the draft, and
    the answers are the colour, kind, shape the fields hold."""
    loaded = load_character(path)
    draft = page.evaluate("designer.draft")
    assert same_character(loaded, load_draft(draft)[0])
    rising = loaded.creativity.rising_action
    [blink] = rising.responses[Shape.SPIKES].parts
    assert isinstance(blink, Blink)
    shown = page.input_value(f"#f-{RISING}-spikes-blink-color")
    assert blink.color == Color.parse(shown) == Color.parse("red")
    assert blink.kind == page.input_value(f"#f-{RISING}-spikes-blink-kind") == "instant"
    [move] = rising.responses[Shape.CIRCLE].parts
    assert isinstance(move, Move)
    assert move.shape == page.input_value(f"#f-{RISING}-circle-move-shape") == "circle"
    assert loaded.name == page.input_value("#f-name") == "Red Fox"


def test_build_from_blank_by_pointer_save_check_and_use(
    design: Any, designer_sim: SimProcess, folder: Path, tmp_path: Path
) -> None:
    p = design
    p.click("#start-blank")
    assert checked(p)["valid"] is False  # no name yet: nothing can be saved
    assert p.is_disabled("#use") and p.get_attribute("#download", "aria-disabled") == "true"
    p.click("#f-name")
    p.keyboard.type("Red Fox")
    p.click(f"#d-f-{RISING}-spikes > summary")
    p.click(f"#f-{RISING}-spikes-has-blink")
    p.fill(f"#f-{RISING}-spikes-blink-color", "red")
    p.click(f"#d-f-{RISING}-circle > summary")
    p.click(f"#f-{RISING}-circle-has-move")
    p.select_option(f"#f-{RISING}-circle-move-shape", "circle")
    report = checked(p)
    assert report["valid"], report["problems"]
    board = {c["shape"]: c for c in report["board"][0]["cells"]}
    assert board["spikes"]["answers"][0]["summary"] == "red instant light"
    assert (
        p.locator("#board td[data-phase=rising_action][data-shape=spikes]")
        .inner_text()
        .startswith("red instant light")
    )
    path = download(p, tmp_path)
    assert path.name == "red-fox.toml"
    done = cli_run("check", str(path))
    assert done.returncode == 0 and ": valid — Red Fox" in done.stdout, done.stderr
    assert_form_is_the_file(p, path)
    # saved into the robot's folder: listed, and a session can start with it by name
    p.click("#save")
    p.locator("#tools-message", has_text="Saved on the robot as “red-fox”").wait_for()
    assert (folder / "red-fox.toml").read_text(encoding="utf-8") == path.read_text(encoding="utf-8")
    listed = cli_run("characters", env={**os.environ, CHARACTERS_DIR_ENV: str(folder)})
    assert "red-fox" in listed.stdout
    # the preview plays the arc through the engine; the scrubber shows the light then
    p.click("#preview")
    p.wait_for_selector("#story:not([hidden])", timeout=30000)
    story = p.evaluate("designer.story")
    assert story["end_reason"] == "story_end"
    red = next(b for b in story["behaviours"] if b["info"].get("shape") == "spikes")
    p.eval_on_selector(
        "#scrub", "(s, t) => { s.value = t; s.dispatchEvent(new Event('input')); }", red["t"] + 0.1
    )
    assert p.get_attribute("#story-light", "data-light") == "#ff0000"
    # what plays, not the shape it mirrors: the designed red blink
    assert p.text_content("#story-doing") == (
        "Answering your zig-zag: red instant light (copying your shape)"
    )
    IMG.mkdir(parents=True, exist_ok=True)
    p.add_style_tag(content="header, .sticky { position: static !important; }")
    p.locator("#story-card").screenshot(path=str(IMG / "designer-story.png"))
    # "Use it now", then a zig-zag on the panel's mat: answered with the designed red blink
    p.click("#use")
    p.locator("#tools-message", has_text="Red Fox is playing now").wait_for()
    p.click("#go-panel")
    p.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    p.wait_for_function("document.getElementById('character-name').textContent === 'Red Fox'")
    held_zigzag(p)
    p.wait_for_function("document.documentElement.dataset.light === '#ff0000'", timeout=15000)
    with urllib.request.urlopen(designer_sim.url + "api/log", timeout=5) as r:
        records = [json.loads(line) for line in r.read().decode().splitlines()]
    answer = next(r for r in records if r["type"] == "behavior_start" and r["role"] == "creativity")
    assert (answer["shape"], answer["technique"]) == ("spikes", "mirror")
    assert [(part["blink"], part["color"]) for part in answer["parts"]] == [("instant", "#ff0000")]


def test_build_from_blank_by_keyboard_alone(design: Any, tmp_path: Path) -> None:
    p = design
    kb = p.keyboard
    tab_to(p, "#start-blank")
    kb.press("Enter")
    tab_to(p, "#f-name")
    kb.type("Red Fox")
    tab_to(p, f"#d-f-{RISING}-spikes > summary")
    kb.press("Enter")
    tab_to(p, f"#f-{RISING}-spikes-has-blink")
    kb.press("Space")
    tab_to(p, f"#f-{RISING}-spikes-blink-color")
    kb.press("Control+A")
    kb.type("red")
    tab_to(p, f"#d-f-{RISING}-circle > summary")
    kb.press("Enter")
    tab_to(p, f"#f-{RISING}-circle-has-move")
    kb.press("Space")
    tab_to(p, f"#f-{RISING}-circle-move-shape")
    for _ in range(8):  # the arrow keys walk the list (straight, spikes, rect, …, circle)
        if p.input_value(f"#f-{RISING}-circle-move-shape") == "circle":
            break
        kb.press("ArrowDown")
    report = checked(p)
    assert report["valid"], report["problems"]
    path = download(p, tmp_path, keyboard=True)
    assert cli_run("check", str(path)).returncode == 0
    assert_form_is_the_file(p, path)
    # every control the keyboard passed had a visible focus ring
    ring = p.evaluate("getComputedStyle(document.activeElement).outlineStyle")
    assert ring == "solid"
    # undo by keyboard takes the last edit back
    tab_to(p, "#undo")
    kb.press("Enter")
    assert checked(p) and p.input_value(f"#f-{RISING}-circle-move-shape") != "circle"


def test_try_it_shows_the_picked_colour_as_the_robots_light(
    design: Any, designer_sim: SimProcess
) -> None:
    p = design
    p.click("#start-blank")
    p.click("#f-name")
    p.keyboard.type("Tryer")
    p.click("#f-general-hello-has-blink")
    p.fill("#f-general-hello-blink-repetitions", "2")
    p.eval_on_selector(
        "#f-general-hello-blink-color-picker",
        "(e) => { e.value = '#12c0ff'; e.dispatchEvent(new Event('input')); }",
    )
    assert p.input_value("#f-general-hello-blink-brightness") == "high"
    assert p.input_value("#f-general-hello-blink-kind") == "instant"
    checked(p)
    t0 = p.evaluate("performance.now()")
    p.click("#f-general-hello-try")
    p.wait_for_function("document.documentElement.dataset.light === '#12c0ff'", timeout=3000)
    took = p.evaluate("performance.now()") - t0
    print(f"try it → the robot's light in the page: {took:.0f} ms of page time")
    assert p.get_attribute("#robot", "aria-label") == "the robot's light: #12c0ff"
    # STOP is on this page too: what Try it plays can always be stopped from here
    p.click("#stop")
    p.locator("#tools-message", has_text="Stopped").wait_for()
    assert designer_sim.wait_status("ended")["end_reason"] == "panel_stop"


def test_an_out_of_range_value_shows_beside_its_field_and_blocks_saving(
    design: Any, tmp_path: Path
) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Broken")
    p.click("#f-general-hello-has-blink")
    p.fill("#f-general-hello-blink-seconds", "-1")
    report = checked(p)
    assert report["problems"] == [
        {
            "path": "general.hello.blink.seconds",
            "message": f"must be a number > 0 and ≤ {MAX_STORY_SECONDS:g}, got -1",
        }
    ]
    error = p.locator("#err-f-general-hello-blink-seconds")
    assert (
        error.is_visible()
        and error.inner_text() == f"✗ must be a number > 0 and ≤ {MAX_STORY_SECONDS:g}, got -1"
    )
    assert p.get_attribute("#f-general-hello-blink-seconds", "aria-invalid") == "true"
    # beside its field: just below it, in the same box
    box = p.locator("#f-general-hello-blink-seconds").bounding_box()
    err = error.bounding_box()
    assert 0 <= err["y"] - (box["y"] + box["height"]) < 60 and abs(err["x"] - box["x"]) < 5
    assert p.is_disabled("#use") and p.is_disabled("#save")
    assert p.get_attribute("#download", "href") is None
    assert "✗ 1 problem" in p.text_content("#verdict")
    p.fill("#f-general-hello-blink-seconds", "0.5")
    assert checked(p)["valid"] and not error.is_visible() and not p.is_disabled("#use")


def test_five_flashes_a_second_warn_in_the_page_and_from_check(design: Any, tmp_path: Path) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Strobe")
    p.click("#f-general-hello-has-blink")
    p.fill("#f-general-hello-blink-color", "white")
    p.fill("#f-general-hello-blink-repetitions", "10")
    p.fill("#f-general-hello-blink-seconds", "0.2")
    report = checked(p)
    assert report["valid"] and [w["path"] for w in report["warnings"]] == ["general.hello.blink"]
    beside = p.locator("#err-f-general-hello-blink .warning")
    assert beside.inner_text().startswith("⚠ flashes 5 times a second at a bright level")
    assert "1 warning" in p.text_content("#verdict")
    path = download(p, tmp_path)
    done = cli_run("check", str(path))
    assert done.returncode == 0
    assert "warning: general.hello.blink: flashes 5 times a second" in done.stdout


def test_the_draft_survives_a_reload_and_undo_redo(design: Any) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Kept")
    checked(p)
    p.reload()
    p.wait_for_function("window.designer && designer.started")
    assert p.is_visible("#restore") and p.text_content("#restore-name") == "Kept"
    p.click("#restore-yes")
    assert p.input_value("#f-name") == "Kept"
    p.click("#f-general-hello-has-blink")
    assert p.is_visible("#f-general-hello-blink-kind")
    p.click("#undo")
    assert not p.locator("#f-general-hello-blink-kind").count()
    p.click("#redo")
    assert p.is_visible("#f-general-hello-blink-kind")


@pytest.mark.parametrize(("width", "height"), [(1280, 800), (390, 844)])
def test_designer_and_panel_have_no_serious_accessibility_violation_and_fit(
    browser: Any, designer_sim: SimProcess, width: int, height: int
) -> None:
    p = _page(browser, designer_sim.url + "design", width, height)
    p.select_option("#start-select", "mickey")
    p.click("#start-load")
    p.wait_for_function("designer.draft.name === 'Mickey'")
    checked(p)
    assert axe_violations(p) == []
    # nothing wider than the screen (the board scrolls inside its own box)
    assert p.evaluate("document.documentElement.scrollWidth") <= width
    IMG.mkdir(parents=True, exist_ok=True)
    p.screenshot(path=str(IMG / f"designer-{width}.png"))
    # the sticky header and toolbar would cover the top of a picture of one card
    p.add_style_tag(content="header, .sticky { position: static !important; }")
    p.locator("#board-card").screenshot(path=str(IMG / f"designer-board-{width}.png"))
    p.goto(designer_sim.url)
    p.wait_for_function("window.yolo && yolo.config && yolo.frames > 2")
    assert axe_violations(p) == []
    assert p.locator("#design-link").get_attribute("href") == "design"
    p.context.close()


def test_start_from_a_file_the_user_opens(design: Any, tmp_path: Path) -> None:
    path = tmp_path / "opened.toml"
    path.write_text(
        'name = "Opened"\n[creativity.climax.responses.every]\nmove = { shape = "loops" }\n',
        encoding="utf-8",
    )
    design.set_input_files("#open-file", str(path))
    design.wait_for_function("designer.draft.name === 'Opened'")
    assert design.input_value("#f-creativity-climax-responses-every-move-shape") == "loops"
    report = checked(design)
    assert report["valid"] and all(not c["empty"] for c in report["board"][1]["cells"])
    assert design.is_visible("#err-f-creativity-rising_action-responses .note")


def test_the_designer_works_under_its_own_content_security_policy(
    browser: Any, designer_sim: SimProcess, tmp_path: Path
) -> None:
    """No bypass: the page's scripts, its WebSocket and the file download all pass the
    panel's CSP (no inline script, no eval)."""
    context = browser.new_context(accept_downloads=True)
    p = context.new_page()
    refused: list[str] = []
    p.on(
        "console", lambda m: refused.append(m.text) if "Content Security Policy" in m.text else None
    )
    p.goto(designer_sim.url + "design")
    p.click("#start-blank")
    p.fill("#f-name", "Under CSP")
    p.locator("#verdict", has_text="Valid").wait_for()
    assert download(p, tmp_path).name == "under-csp.toml"
    p.locator("#robot-words", has_text="robot:").wait_for()
    assert "connecting" not in p.text_content("#robot-words")
    # "Play the story on the robot": a session with it, and the panel to play it
    p.click("#play-story")
    p.locator("#character-name", has_text="Under CSP").wait_for()
    assert refused == []
    context.close()


def test_the_page_speaks_a_parents_words_not_the_logs(
    design: Any, designer_sim: SimProcess
) -> None:
    p = design
    p.select_option("#start-select", "mickey")
    p.click("#start-load")
    p.wait_for_function("designer.draft.name === 'Mickey'")
    checked(p)
    labels = p.eval_on_selector(
        "select[id$='-move-shape']",
        "s => Object.fromEntries([...s.options].filter(o => o.value).map(o => [o.value, o.text]))",
    )
    assert labels == {
        "straight": "straight line",
        "spikes": "zig-zag",
        "rect": "rectangle",
        "forward_and_back": "forward-and-back",
        "circle": "circle",
        "loops": "loops",
        "curved": "wave",
        "echo": "replay the child's own path",
    }
    summaries = p.eval_on_selector_all(
        f"[id^='d-f-{RISING}'] > summary", "ss => ss.map(s => s.firstChild.textContent)"
    )
    assert summaries[:3] == ["Answer to a zig-zag", "Answer to a wave", "Answer to loops"]
    page_text = p.inner_text("main")
    for code in ("registered kind", "[r, g, b]", "(0–1000)", "a loops", "forward and back"):
        assert code not in page_text, code
    board = p.inner_text("#board")
    for word in ("spikes", "curved", "rect ", "forward_and_back"):
        assert word not in board, word
    # the header names the robot's light by its colour's name
    p.click("#start-blank")
    p.fill("#f-name", "Named")
    p.click("#f-general-hello-has-blink")
    p.fill("#f-general-hello-blink-color", "red")
    p.fill("#f-general-hello-blink-repetitions", "3")
    checked(p)
    p.click("#stop")
    p.locator("#tools-message", has_text="Stopped").wait_for()
    p.click("#f-general-hello-try")
    p.locator("#robot-words", has_text="light red").wait_for(timeout=3000)
    assert p.get_attribute("#robot", "aria-label") == "the robot's light: red"
    # a new session plays: "Stopped" is gone
    assert not p.is_visible("#tools-message")
    p.click("#stop")


def test_same_answers_in_every_part_in_one_undoable_step(design: Any) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Everywhere")
    p.click(f"#d-f-{RISING}-spikes > summary")
    p.click(f"#f-{RISING}-spikes-has-blink")
    p.fill(f"#f-{RISING}-spikes-blink-color", "red")
    checked(p)
    p.click("#f-creativity-rising_action-responses-everywhere")
    report = checked(p)
    answers = p.evaluate("designer.draft.creativity")
    red = {
        "spikes": {
            "blink": {
                "kind": "instant",
                "color": "red",
                "brightness": "high",
                "repetitions": 1,
                "seconds": 1.0,
                "end_color": "black",
            }
        }
    }
    assert answers["rising_action"]["responses"] == red
    assert answers["climax"]["responses"] == red == answers["falling_action"]["responses"]
    assert [row["cells"][0]["answers"][0]["summary"] for row in report["board"]] == [
        "red instant light"
    ] * 3
    assert p.input_value("#f-creativity-falling_action-responses-spikes-blink-color") == "red"
    assert "Undo takes it back" in p.text_content("#tools-message")
    p.click("#undo")
    after = p.evaluate("designer.draft.creativity")
    assert "climax" not in after and "falling_action" not in after
    assert after["rising_action"]["responses"] == red


def test_bring_it_back_keeps_the_undo_history(design: Any) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Kept")
    p.click("#f-general-hello-has-blink")
    checked(p)
    p.reload()
    p.wait_for_function("window.designer && designer.started")
    p.click("#restore-yes")
    assert p.is_visible("#f-general-hello-blink-kind")
    assert "still undoable" in p.text_content("#tools-message")
    p.click("#undo")  # the step made before the reload
    assert not p.locator("#f-general-hello-blink-kind").count()
    assert p.input_value("#f-name") == "Kept"


@pytest.mark.parametrize("by", ["tap", "keyboard"])
def test_the_originals_term_opens_by_tap_or_keyboard(
    browser: Any, designer_sim: SimProcess, by: str
) -> None:
    p = _page(browser, designer_sim.url + "design", 390, 844)
    p.click("#start-blank")
    term = p.locator("#f-general-minimum_touch_seconds-term")
    assert not term.is_visible()
    button = p.locator("#f-general-minimum_touch_seconds").locator(
        "xpath=preceding-sibling::div[@class='label-row']/button"
    )
    if by == "tap":
        button.click()
    else:
        button.focus()
        p.keyboard.press("Enter")
    assert term.is_visible()
    assert term.inner_text() == "In the original software: minimumTouchTimeInSeconds"
    assert button.get_attribute("aria-expanded") == "true"
    p.context.close()


def test_header_and_tools_bar_are_compact_at_1280x800(
    browser: Any, designer_sim: SimProcess
) -> None:
    p = _page(browser, designer_sim.url + "design", 1280, 800)
    p.select_option("#start-select", "mickey")
    p.click("#start-load")
    p.wait_for_function("designer.draft.name === 'Mickey'")
    checked(p)
    p.mouse.wheel(0, 1500)  # scrolled: both stick to the top
    p.wait_for_function("window.scrollY > 1000")
    covered = p.evaluate("document.querySelector('#tools').getBoundingClientRect().bottom")
    header = p.evaluate("document.querySelector('header').getBoundingClientRect().height")
    print(f"header {header:.0f} px, header + tools bar {covered:.0f} px of 800")
    assert covered <= 120
    p.context.close()


def test_an_answer_longer_than_its_part_warns_beside_it(design: Any) -> None:
    p = design
    p.click("#start-blank")
    p.fill("#f-name", "Long")
    p.fill("#f-creativity-rising_action-minutes", "1")
    p.click(f"#d-f-{RISING}-spikes > summary")
    p.click(f"#f-{RISING}-spikes-has-blink")
    p.fill(f"#f-{RISING}-spikes-blink-repetitions", "1000")
    report = checked(p)
    assert report["valid"] and report["warnings"] == [
        {
            "path": "creativity.rising_action.responses.spikes",
            "message": "lasts 16.7 min, longer than its part of the story (1 min)",
        }
    ]
    beside = p.locator(f"#err-f-{RISING}-spikes .warning")
    assert beside.inner_text() == "⚠ lasts 16.7 min, longer than its part of the story (1 min)"
    assert "1 warning" in p.text_content("#verdict")
    assert p.text_content("#warnings-count") == "⚠ 1 warning: show"
