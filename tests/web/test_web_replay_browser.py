"""``replay LOG --panel`` in Debian's headless chromium: a replay can only be watched."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.web.web_support import IMG, LiveServer
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.web.replay import ReplayController

pytestmark = pytest.mark.browser

LIVE_CONTROLS = ("#end", "#character-select", "#upload", "#behavior-select", "#play")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The log of the review's repro: Mickey, football, seed 3 (its shapes recognised)."""
    path = tmp_path_factory.mktemp("replay-page") / "s.jsonl"
    args = ["simulate", "-c", "mickey", "-s", "football", "--seed", "3", "-q"]
    assert main([*args, "--log", str(path)]) == 0
    return path


@pytest.fixture
def replay_page(browser: Any, recorded: Path) -> Iterator[tuple[Any, ReplayController]]:
    """The page on a replay that is not started: the test sets the time it shows."""
    controller = ReplayController(read_log(recorded), speed=1.0)
    shape = [r for r in read_log(recorded) if r["type"] == "shape"][-1]
    controller.publish_at(float(shape["t"]) + 0.5)  # just after the last shape
    server = LiveServer(controller)
    context = browser.new_context(viewport={"width": 1280, "height": 900}, bypass_csp=True)
    page = context.new_page()
    try:
        page.goto(server.url)
        page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 0")
        yield page, controller
    finally:
        context.close()
        server.close()


def test_a_replay_shows_no_live_controls(replay_page: tuple[Any, ReplayController]) -> None:
    page, _ = replay_page
    assert page.evaluate("Boolean(yolo.config.replay)")
    for selector in LIVE_CONTROLS:
        assert not page.is_visible(selector), f"{selector} is shown in a replay"
    assert not page.is_visible("#time-controls") and not page.is_visible("#study")
    assert page.is_visible("#replay-note") and page.is_visible("#download")
    assert page.get_attribute("#stop", "title") == "End the replay"
    page.screenshot(path=str(IMG / "replay-panel.png"))


def test_start_plays_the_replay_again_from_the_beginning(
    replay_page: tuple[Any, ReplayController],
) -> None:
    page, _ = replay_page
    assert page.text_content("#start") == "Replay from the start"
    shown = page.evaluate("yolo.state.t")
    assert shown > 100  # the fixture shows a time late in the session
    page.click("#start")
    back = "t => yolo.state.status === 'running' && yolo.state.t < t / 2"
    page.wait_for_function(back, arg=shown)


def test_a_replay_shows_its_shapes_without_the_no_recogniser_note(
    replay_page: tuple[Any, ReplayController],
) -> None:
    page, _ = replay_page
    page.wait_for_function("document.getElementById('shape').textContent !== 'none yet'")
    shape = page.evaluate("yolo.state.shape")
    assert page.text_content("#confidence") == f"{round(shape['confidence'] * 100)} %"
    assert not page.is_visible("#recognizer-note")


def test_a_live_panel_still_has_its_controls(page: Any) -> None:
    assert page.text_content("#start") == "Start a new story"
    for selector in LIVE_CONTROLS:
        assert page.is_visible(selector), f"{selector} is hidden on the live panel"
    assert not page.is_visible("#replay-note")
