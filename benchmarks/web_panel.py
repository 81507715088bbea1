"""Benchmark of the web panel: state update rate, and touch in the page → white light in the page.

Run: ``.venv/bin/python benchmarks/web_panel.py [--seconds 5] [--touches 20]``

It starts ``yolo-robot sim`` on a free loopback port in its own process (as a user would),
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
import contextlib
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator

from websockets.sync.client import connect

from yolo_robot.testing import CHROMIUM, CHROMIUM_ARGS


def start_sim() -> tuple[subprocess.Popen[str], str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "yolo_robot.apps.cli", "sim", "--no-browser", "--port", "0"],
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    url = line.split(" at ")[1].strip().replace("localhost", "127.0.0.1")
    return proc, url


@contextlib.contextmanager
def sim_running() -> Iterator[str]:
    """A ``yolo-robot sim`` for the body of the ``with``: its URL; stopped (Ctrl-C) after."""
    proc, url = start_sim()
    try:
        yield url
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(10)


def update_rate(url: str, seconds: float) -> None:
    ws_url = url.replace("http", "ws") + "ws"
    with connect(ws_url) as ws, connect(ws_url):  # the second one never reads
        first: dict[str, object] = {}
        while not first:
            msg = json.loads(ws.recv())
            if msg["type"] == "state" and msg["status"] == "running":
                first = msg
        t0, n, last_msg = time.monotonic(), 0, first
        gaps: list[float] = []
        last = t0
        while time.monotonic() - t0 < seconds:
            msg = json.loads(ws.recv())
            if msg["type"] == "state":
                now = time.monotonic()
                n += 1
                gaps.append(now - last)
                last, last_msg = now, msg
        wall = time.monotonic() - t0
    ticks = int(last_msg["ticks"]) - int(first["ticks"])  # type: ignore[call-overload]
    print(f"state updates: {n / wall:.1f} per second over {wall:.1f} s (one reading client)")
    print(
        f"  gap between updates: median {1000 * statistics.median(gaps):.1f} ms, "
        f"max {1000 * max(gaps):.1f} ms"
    )
    print(
        f"control loop meanwhile: {ticks / wall:.1f} ticks/s (target 50 Hz), "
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
    print(
        f"touch → white light in the page: first touch, right after the page loaded "
        f"(browser still starting up), {first:.1f} ms"
    )
    ranked = sorted(rest)
    p90 = ranked[math.ceil(0.9 * len(ranked)) - 1]
    print(
        f"  next {len(rest)} touches: median {statistics.median(rest):.1f} ms, "
        f"p90 {p90:.1f} ms, p95 {ranked[int(0.95 * (len(ranked) - 1))]:.1f} ms, "
        f"max {max(rest):.1f} ms (target: median < 100 ms, p90 < 150 ms)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--touches", type=int, default=20)
    args = parser.parse_args()
    # Exuberant (the default character): its puppeteer is white at full brightness
    # (#ffffff) and nothing else it shows is, so each touch's white is unambiguous.
    with sim_running() as url:
        update_rate(url, args.seconds)
        touch_latency(url, args.touches)


if __name__ == "__main__":
    main()
