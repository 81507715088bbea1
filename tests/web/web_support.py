"""Shared pieces of the web tests: paths, chromium flags, a live uvicorn server."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
REPO = Path(__file__).resolve().parents[2]
IMG = REPO / "docs" / "img"
BASE = "http://127.0.0.1"
WS_URL = "ws://127.0.0.1/ws"


class LiveServer:
    """uvicorn serving one controller on a free loopback port, in a background thread."""

    def __init__(self, controller: PanelController, **app_options: Any) -> None:
        import uvicorn

        from yolo_robot.apps.web_cli import bind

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
