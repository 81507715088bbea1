"""Fixtures for the web panel: controllers, a ``yolo-robot sim`` process, headless chromium."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

pytest.importorskip("starlette", reason="pip install 'yolo-robot[web]'")
pytest.importorskip("uvicorn", reason="pip install 'yolo-robot[web]'")
pytest.importorskip("websockets", reason="pip install 'yolo-robot[web]'")

from starlette.testclient import TestClient

from tests.web.web_support import BASE, SimProcess
from yolo_robot.clock import ManualTime
from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController


class SteppedClient(TestClient):
    """A TestClient of a stepped panel: the WebSocket helpers let its ``wall`` time pass
    while they wait for a state (tests/web/test_web_api.py ``WS.until``)."""

    def __init__(self, app: Any, wall: ManualTime) -> None:
        super().__init__(app, base_url=BASE)
        self.wall = wall


@pytest.fixture
def wall() -> ManualTime:
    """The wall time of a stepped panel: nothing happens in its session until a test
    advances it (``wall.advance(1.5)``: the loop runs the ticks due by then)."""
    return ManualTime()


@pytest.fixture
def stepped(wall: ManualTime) -> Iterator[PanelController]:
    c = PanelController("exuberant", seed=7, wall=wall)
    c.start()
    yield c
    c.shutdown()


@pytest.fixture
def controller(stepped: PanelController) -> PanelController:
    """The panel of the API tests: stepped, so no test waits for the machine's clock."""
    return stepped


@pytest.fixture
def stepped_client(stepped: PanelController) -> Iterator[TestClient]:
    """A plain client of the stepped panel: the test alone says when time passes."""
    with TestClient(create_app(stepped), base_url=BASE) as tc:
        yield tc


@pytest.fixture
def client(stepped: PanelController, wall: ManualTime) -> Iterator[SteppedClient]:
    """A client whose WebSocket waits step the panel's time (a tick per frame)."""
    with SteppedClient(create_app(stepped), wall) as tc:
        yield tc


@pytest.fixture(scope="session")
def sim() -> Iterator[SimProcess]:
    server = SimProcess("--seed", "11")
    yield server
    server.close()


@pytest.fixture
def page(browser: Any, sim: SimProcess) -> Iterator[Any]:
    """A fresh page on a fresh session of Exuberant at 1× speed."""
    for msg in ({"type": "pause", "paused": False}, {"type": "speed", "value": 1}):
        assert sim.command(**msg)["type"] == "ok"
    assert sim.command(type="character", name="exuberant")["type"] == "ok"
    context = browser.new_context(viewport={"width": 1280, "height": 900}, bypass_csp=True)
    p = context.new_page()
    p.goto(sim.url)
    p.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    yield p
    context.close()
