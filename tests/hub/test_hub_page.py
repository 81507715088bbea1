"""The classroom page in Debian's chromium: tiles, STOP ALL, a robot's collected logs."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from typing import Any

import pytest

from tests.hub.conftest import HubEnv, free_port
from tests.hub.test_hub_mqtt import wait_for

pytestmark = pytest.mark.browser


@pytest.fixture
def page(browser: Any, hub: HubEnv) -> Iterator[tuple[Any, HubEnv]]:
    uvicorn = pytest.importorskip("uvicorn", reason="pip install 'yolo-robot[web]'")

    from yolo_robot.hub.app import create_hub_app

    collector = hub.collector()
    port = free_port()
    server = uvicorn.Server(
        uvicorn.Config(create_hub_app(collector), host="127.0.0.1", port=port, log_level="warning")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    assert wait_for(lambda: server.started, 10)
    try:
        context = browser.new_context()
        p = context.new_page()
        p.goto(f"http://127.0.0.1:{port}/")
        yield p, hub
        context.close()
    finally:
        server.should_exit = True
        thread.join(10)


def test_tiles_stop_all_and_logs(page: tuple[Any, HubEnv]) -> None:
    p, hub = page
    robots = [hub.robot(f"r{i}", seed=i) for i in (1, 2)]
    p.wait_for_selector("article[data-robot=r2] .badge.online", timeout=30000)
    assert p.locator("article.tile").count() == 2
    assert "2 robot(s): 2 online" in p.locator("#summary").text_content()
    p.click("#stop-all")
    p.locator("#message", has_text="stop all: 2 of 2 robot(s) confirmed").wait_for(timeout=20000)
    assert wait_for(lambda: all(not r.controller.running for r in robots))
    p.locator("article[data-robot=r1] details summary").click()
    link = p.locator("article[data-robot=r1] details a").first
    link.wait_for(timeout=20000)
    sid = robots[0]._current.session_id if robots[0]._current else "?"
    assert link.get_attribute("href") == f"/api/robots/r1/logs/{sid}.jsonl"


def test_tiles_speak_the_panels_plain_words_and_the_page_has_no_404(
    page: tuple[Any, HubEnv],
) -> None:
    p, hub = page
    missing: list[str] = []
    errors: list[str] = []
    p.on("response", lambda r: missing.append(r.url) if r.status >= 400 else None)
    p.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    p.reload()
    robot = hub.robot("r1", seed=1)
    tile = "article[data-robot=r1]"
    p.wait_for_selector(f"{tile} .badge.online", timeout=30000)
    assert wait_for(lambda: robot.controller.running)
    robot.controller.hold()
    held = p.locator(f"{tile} dd", has_text="Being held: it glows while you hold it")
    held.wait_for(timeout=20000)
    assert "puppeteer" in (held.get_attribute("title") or "")
    phase = p.locator(f"{tile} dl dd").nth(1)
    assert wait_for(lambda: phase.get_attribute("title") == "rising_action", 20)
    assert phase.text_content() == "beginning (rising action)"
    robot.controller.release()  # an answer to the touch starts, then STOP ALL
    held.wait_for(state="detached", timeout=20000)
    p.click("#stop-all")
    ended = p.locator(f"{tile} dd", has_text="stopped from the classroom panel")
    ended.wait_for(timeout=20000)
    assert ended.get_attribute("title") == "ended: hub_stop"
    assert phase.text_content() == "—"  # a stopped robot is in no part of a story
    assert p.locator(f"{tile} .touched").count() == 0  # an ended session is not held
    texts = p.locator(f"{tile} dl dd").all_text_contents()
    assert not any(t in ("ended", "puppeteer", "rising_action") for t in texts), texts
    assert not any("Answering" in t or "Saying" in t for t in texts), texts
    assert missing == [] and errors == [], (missing, errors)


def test_a_tile_keeps_updating_after_its_own_button_and_one_odd_robot_blanks_nothing(
    page: tuple[Any, HubEnv],
) -> None:
    from tests.hub.test_hub_mqtt import Probe

    p, hub = page
    robot = hub.robot("r1", seed=1)
    tile = "article[data-robot=r1]"
    p.wait_for_selector(f"{tile} .badge.online", timeout=30000)
    assert wait_for(lambda: robot.controller.running)
    # The clicked button keeps the focus; the tile must still show what happened.
    p.click(f"{tile} button.stop")
    p.locator(f"{tile} dd", has_text="stopped from the classroom panel").wait_for(timeout=20000)
    p.click(f"{tile} button:text('Start')")
    assert wait_for(lambda: robot.controller.running, 20)
    p.locator(f"{tile} dd", has_text="stopped from the classroom panel").wait_for(
        state="detached", timeout=20000
    )
    # A login that publishes an info the page does not expect costs nobody a tile.
    evil = Probe(hub.add_robot("evil"), "evil")
    try:
        assert evil.connected.wait(5)
        evil.client.publish(
            "yolo/v1/evil/info", b'{"name":"evil","groups":"x","characters":[1]}', 1, True
        )
        evil.client.publish("yolo/v1/evil/connection", b'{"status":"online"}', 1, True)
        p.wait_for_selector("article[data-robot=evil]", timeout=20000)
        assert p.locator(f"{tile} button.stop").count() == 1
        assert p.locator("article[data-robot=evil] select option").count() == 0
    finally:
        evil.close()


def test_the_classroom_page_has_no_serious_accessibility_violation(
    page: tuple[Any, HubEnv],
) -> None:
    """axe-core (npm, pinned by the lockfile) on the hub with a robot's tile shown."""
    from tests.web.axe_support import axe_violations

    p, hub = page
    hub.robot("r1", seed=1)
    p.wait_for_selector("article[data-robot=r1] .badge.online", timeout=30000)
    assert axe_violations(p) == []
