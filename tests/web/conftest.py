"""Fixtures for the web panel: controllers, a live server in a thread, a headless chromium."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")

from starlette.testclient import TestClient
from web_support import BASE, CHROMIUM, CHROMIUM_ARGS, LiveServer

from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController


@pytest.fixture
def controller() -> Iterator[PanelController]:
    c = PanelController("exuberant", seed=7)
    c.start()
    yield c
    c.shutdown()


@pytest.fixture
def client(controller: PanelController) -> Iterator[TestClient]:
    with TestClient(create_app(controller), base_url=BASE) as tc:
        yield tc


@pytest.fixture(scope="session")
def live_server() -> Iterator[LiveServer]:
    server = LiveServer(PanelController("exuberant", seed=11))
    yield server
    server.close()


@pytest.fixture(scope="session")
def browser() -> Iterator[Any]:
    if not CHROMIUM.exists():
        pytest.skip("Debian's chromium is not installed (apt-get install -y chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("the playwright Python package is not installed")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any, live_server: LiveServer) -> Iterator[Any]:
    """A fresh page on a fresh session of Exuberant at 1× speed."""
    c = live_server.controller
    c.set_paused(False)
    c.set_speed(1.0)
    c.choose_character("exuberant")
    context = browser.new_context(viewport={"width": 1280, "height": 900}, bypass_csp=True)
    p = context.new_page()
    p.goto(live_server.url)
    p.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    yield p
    context.close()
