"""Benchmark of the character designer: what a person waits for, end to end.

Run: ``.venv/bin/python benchmarks/designer.py [--repeat 20]``

It starts ``yolo-robot sim`` on a free loopback port in its own process (as a user would),
then
1. times ``POST /api/design/check`` over HTTP for each shipped character's draft (the
   check that runs after every edit: loader, TOML written and read back, the board);
2. times ``POST /api/design/preview`` (the whole story in virtual time) for each;
3. measures the session's control loop (ticks a second, from the state frames) while the
   longest shipped story is previewed in the same process: a preview must not starve it;
4. in Debian's headless chromium (when there), measures in the page's own clock the time
   from typing a value to the verdict saying valid again, and from pressing "Try it" to
   the page showing the picked colour as the robot's light.
Figures are printed, never asserted (timing belongs here, not in tests).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
import urllib.request
from typing import Any

# run as a script from the repository: its own folder is on the path
from web_panel import sim_running  # type: ignore[import-not-found]
from yolo_robot.characters import find_character, list_characters
from yolo_robot.testing import CHROMIUM, CHROMIUM_ARGS


def post(url: str, body: dict[str, Any]) -> tuple[float, dict[str, Any]]:
    data = json.dumps(body).encode()
    request = urllib.request.Request(url, data, {"Content-Type": "application/json"})
    t0 = time.perf_counter()
    with urllib.request.urlopen(request, timeout=120) as r:
        reply: dict[str, Any] = json.loads(r.read())
    return (time.perf_counter() - t0) * 1000, reply


def get(url: str) -> dict[str, Any]:
    with urllib.request.urlopen(url, timeout=30) as r:
        data: dict[str, Any] = json.loads(r.read())
        return data


def server_side(url: str, repeat: int) -> None:
    print(f"{'character':12s}  check p50 ms  check max ms  preview s  story min")
    for name in list_characters():
        draft = get(f"{url}api/design/start?name={name}")["draft"]
        times = [post(url + "api/design/check", {"draft": draft})[0] for _ in range(repeat)]
        ms, story = post(url + "api/design/preview", {"draft": draft})
        print(
            f"{name:12s}  {statistics.median(times):12.1f}  {max(times):12.1f}  "
            f"{ms / 1000:9.2f}  {story['seconds'] / 60:9.1f}"
        )


def loop_during_preview(url: str) -> None:
    """The session's tick rate while the longest shipped story is previewed beside it."""
    import threading

    from websockets.sync.client import connect

    longest = max(list_characters(), key=lambda n: find_character(n).creativity.total_seconds)
    draft = get(f"{url}api/design/start?name={longest}")["draft"]
    done = threading.Event()
    spent: list[float] = []

    def previewing() -> None:
        spent.append(post(url + "api/design/preview", {"draft": draft})[0])
        done.set()

    with connect(url.replace("http", "ws") + "ws") as ws:
        first = None
        while first is None:
            msg = json.loads(ws.recv())
            if msg["type"] == "state" and msg["status"] == "running":
                first = msg
        t0 = time.monotonic()
        threading.Thread(target=previewing, daemon=True).start()
        gaps, last, last_msg = [], t0, first
        while not done.is_set():
            msg = json.loads(ws.recv())
            if msg["type"] == "state":
                now = time.monotonic()
                gaps.append(now - last)
                last, last_msg = now, msg
        wall = time.monotonic() - t0
    ticks = int(last_msg["ticks"]) - int(first["ticks"])
    print(
        f"control loop while {longest}'s story is previewed ({spent[0] / 1000:.2f} s): "
        f"{ticks / wall:.1f} ticks/s (target 50), longest gap between state frames "
        f"{1000 * max(gaps):.0f} ms"
    )


def in_the_page(url: str, repeat: int) -> None:
    if not CHROMIUM.exists():
        print("chromium is not installed: the page figures are skipped")
        return
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        page = browser.new_context(bypass_csp=True).new_page()
        page.goto(url + "design")
        page.wait_for_function("window.designer && designer.started && designer.report")
        page.click("#start-blank")
        page.fill("#f-name", "Bench")
        page.click("#f-general-hello-has-blink")
        typed, tried = [], []
        for i in range(repeat):
            seconds = f"{0.5 + i / 100:.2f}"
            t0 = page.evaluate("performance.now()")
            page.fill("#f-general-hello-blink-seconds", seconds)
            page.wait_for_function(
                "designer.report && designer.report.valid && !designer.checking"
                " && designer.checkedSeq === designer.seq"
            )
            typed.append(page.evaluate("performance.now()") - t0)
            color = f"#{(0x20 + 7 * i) % 256:02x}c0ff"
            page.eval_on_selector(
                "#f-general-hello-blink-color-picker",
                "(e, c) => { e.value = c; e.dispatchEvent(new Event('input')); }",
                color,
            )
            page.wait_for_function("!designer.checking && designer.checkedSeq === designer.seq")
            t0 = page.evaluate("performance.now()")
            page.click("#f-general-hello-try")
            page.wait_for_function(
                "c => document.documentElement.dataset.light === c", arg=color, timeout=5000
            )
            tried.append(page.evaluate("performance.now()") - t0)
        browser.close()
    rows = (
        ("edit → verdict", typed, "; the check waits 150 ms after a keystroke"),
        ("Try it → robot's light", tried, ""),
    )
    for label, values, note in rows:
        print(
            f"{label:24s} page ms: median {statistics.median(values):6.0f}, "
            f"max {max(values):6.0f} ({len(values)} times{note})"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    with sim_running() as url:
        server_side(url, args.repeat)
        loop_during_preview(url)
        in_the_page(url, args.repeat)


if __name__ == "__main__":
    main()
