"""Shared pieces of the web tests: paths, chromium flags, a live uvicorn server."""

from __future__ import annotations

import os
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController

REPO = Path(__file__).resolve().parents[2]
# The README's screenshots: the browser tests always take them; they replace the committed
# ones only when asked (make screenshots), so a test run leaves the work tree clean.
IMG = (
    REPO / "docs" / "img"
    if os.environ.get("YOLO_UPDATE_SCREENSHOTS") == "1"
    else Path(tempfile.gettempdir()) / "yolo-robot-screenshots"
)
IMG.mkdir(parents=True, exist_ok=True)
BASE = "http://127.0.0.1"
WS_URL = "ws://127.0.0.1/ws"


class LiveServer:
    """uvicorn serving one controller on a free loopback port, in a background thread."""

    def __init__(self, controller: PanelController, **app_options: Any) -> None:
        import uvicorn

        from yolo_robot.web.server import bind

        self.controller = controller
        self.sock = bind("127.0.0.1", 0)
        self.port = self.sock.getsockname()[1]
        self.url = f"http://127.0.0.1:{self.port}/"
        config = uvicorn.Config(
            create_app(controller, **app_options),
            log_level="warning",
            ws="websockets-sansio",
            lifespan="off",
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(
            target=self.server.run, kwargs={"sockets": [self.sock]}, daemon=True
        )
        self.thread.start()
        deadline = time.monotonic() + 10
        while not self.server.started:
            if time.monotonic() > deadline:
                raise RuntimeError("the test server did not start")
            time.sleep(0.02)

    def close(self) -> None:
        self.server.should_exit = True
        self.thread.join(10)
        self.sock.close()
        self.controller.shutdown()


class SimProcess:
    """A real ``yolo-robot sim`` in its own process, steered over its own API.

    The browser tests use it rather than an in-process server: Playwright's client and the
    server would otherwise share one interpreter (and its GIL), which adds tens of ms of
    jitter that a real panel does not have.
    """

    def __init__(self, *args: str) -> None:
        import os
        import subprocess
        import sys

        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        cmd = [sys.executable, "-m", "yolo_robot.apps.cli", "sim", "--no-browser", "--port", "0"]
        self.proc = subprocess.Popen(
            [*cmd, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env
        )
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()
        if " at http" not in line:
            self.proc.kill()
            raise RuntimeError(f"yolo-robot sim did not start: {line!r}")
        self.url = line.split(" at ")[1].strip().replace("localhost", "127.0.0.1")
        self.ws_url = self.url.replace("http", "ws") + "ws"

    def command(self, **msg: Any) -> dict[str, Any]:
        """Send one message over a WebSocket and return its reply."""
        import json

        from websockets.sync.client import connect

        with connect(self.ws_url) as ws:
            ws.send(json.dumps(msg))
            while True:
                reply: dict[str, Any] = json.loads(ws.recv(timeout=10))
                if reply["type"] in ("ok", "error"):
                    return reply

    def state(self) -> dict[str, Any]:
        import json
        import urllib.request

        with urllib.request.urlopen(self.url + "api/state", timeout=5) as r:
            data: dict[str, Any] = json.loads(r.read())
            return data

    def wait_status(self, status: str, seconds: float = 5.0) -> dict[str, Any]:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            s = self.state()
            if s["status"] == status:
                return s
            time.sleep(0.05)
        raise AssertionError(f"status {status!r} not reached")

    def close(self) -> None:
        import signal
        import subprocess

        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


#: The two screens of the first five minutes (issue 24): width, height, touch screen.
SIZES = {"desktop": (1280, 800, False), "phone": (390, 844, True)}


def open_page(browser: Any, sim: SimProcess, size: str, character: str = "exuberant") -> Any:
    """A page on a new session of ``character`` at 1x, at one of SIZES."""
    for msg in ({"type": "pause", "paused": False}, {"type": "speed", "value": 1}):
        assert sim.command(**msg)["type"] == "ok"
    other = "neutral" if character != "neutral" else "exuberant"
    for name in (other, character):  # twice: a new session even if it was running already
        assert sim.command(type="character", name=name)["type"] == "ok"
    w, h, touch = SIZES[size]
    context = browser.new_context(
        viewport={"width": w, "height": h},
        has_touch=touch,
        is_mobile=touch,
        device_scale_factor=1,
        bypass_csp=True,
    )
    page = context.new_page()
    page.goto(sim.url)
    page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
    return page
