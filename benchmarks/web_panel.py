"""Benchmark of the web panel: state update rate, and touch in the page → white light in the page.

Run: ``.venv/bin/python benchmarks/web_panel.py [--seconds 5] [--touches 20]``

It serves the simulator on a free loopback port with uvicorn (as ``yolo-robot sim`` does),
then
1. counts the state frames a WebSocket client receives per second, and the control loop's
   ticks per second meanwhile (with a second client that never reads, to show a stuck
   browser does not slow the robot);
2. in Debian's headless chromium (when there), presses the robot on the page and measures,
   in the page's own clock, the time from the pointer going down to the page showing the
   white puppeteer light; repeated, with the first (cold) touch reported apart.
Figures are printed, never asserted (timing belongs here, not in tests).
"""

from __future__ import annotations

import argparse
import json
import statistics
import threading
import time
from pathlib import Path

import uvicorn
from websockets.sync.client import connect

from yolo_robot.apps.web_cli import bind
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


def serve(controller: PanelController) -> tuple[uvicorn.Server, str, threading.Thread]:
    sock = bind("127.0.0.1", 0)
    url = f"http://127.0.0.1:{sock.getsockname()[1]}/"
    config = uvicorn.Config(
        create_app(controller), log_level="warning", ws="websockets-sansio", lifespan="off"
    )
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.01)
    return server, url, thread


def update_rate(controller: PanelController, url: str, seconds: float) -> None:
    ws_url = url.replace("http", "ws") + "ws"
    live = controller._live
    assert live is not None
    with connect(ws_url) as ws, connect(ws_url):  # the second one never reads
        for _ in range(5):
            ws.recv()
        t0, n, ticks0 = time.monotonic(), 0, live.session.ticks
        gaps: list[float] = []
        last = t0
        while time.monotonic() - t0 < seconds:
            msg = json.loads(ws.recv())
            if msg["type"] == "state":
                now = time.monotonic()
                n += 1
                gaps.append(now - last)
                last = now
        wall = time.monotonic() - t0
        ticks = live.session.ticks - ticks0
    print(f"state updates: {n / wall:.1f} per second over {wall:.1f} s (one reading client)")
    print(
        f"  gap between updates: median {1000 * statistics.median(gaps):.1f} ms, "
        f"max {1000 * max(gaps):.1f} ms"
    )
    print(
        f"control loop meanwhile: {ticks / wall:.1f} ticks/s (target {controller.rate:g} Hz), "
        "with a second client connected that never reads"
    )


def touch_latency(url: str, touches: int) -> None:
    if not CHROMIUM.exists():
        print("touch → white: skipped, /usr/bin/chromium is not installed")
        return
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("touch → white: skipped, the playwright package is not installed")
        return
    delays: list[float] = []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        page = browser.new_context(
            viewport={"width": 1280, "height": 800}, bypass_csp=True
        ).new_page()
        page.goto(url)
        page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
        for _ in range(touches):
            pos = page.evaluate("yolo.robotClientPos()")
            page.mouse.move(pos["x"], pos["y"])
            page.mouse.down()
            page.wait_for_function("document.documentElement.dataset.light === '#ffffff'")
            delays.append(float(page.evaluate("yolo.whiteAt - yolo.touchDownAt")))
            page.wait_for_timeout(150)
            page.mouse.up()
            # wait until the light is not white any more, so the next touch is measured
            page.wait_for_function(
                "document.documentElement.dataset.light !== '#ffffff'", timeout=15000
            )
        browser.close()
    first, rest = delays[0], delays[1:] or delays
    print(f"touch → white light in the page: first (cold) touch {first:.1f} ms")
    print(
        f"  next {len(rest)} touches: median {statistics.median(rest):.1f} ms, "
        f"p95 {sorted(rest)[int(0.95 * (len(rest) - 1))]:.1f} ms, max {max(rest):.1f} ms"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--touches", type=int, default=20)
    args = parser.parse_args()
    # Exuberant's puppeteer is white at full brightness (#ffffff); nothing else it shows is,
    # so each touch's white is unambiguous.
    controller = PanelController("exuberant", seed=1)
    controller.start()
    server, url, thread = serve(controller)
    try:
        update_rate(controller, url, args.seconds)
        touch_latency(url, args.touches)
    finally:
        server.should_exit = True
        thread.join(5)
        controller.shutdown()


if __name__ == "__main__":
    main()
