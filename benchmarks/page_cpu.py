"""Benchmark: how much CPU the panel's page costs, at rest and while playing (issue 24).

Run: ``.venv/bin/python benchmarks/page_cpu.py [--seconds 10] [--size 1280x800]
[--page-js OLD_APP.JS]``

It starts ``yolo-robot sim`` on a free loopback port (as a user would), opens the panel in
Debian's headless chromium and, for each state of the page, prints over ``--seconds``:

- ``main thread``: the page's own task time (CDP ``Performance.getMetrics`` TaskDuration)
  per second of wall time, in % of one core;
- ``renderer`` and ``all chromium``: the CPU time (user + system, from /proc) of the
  page's renderer process and of every chromium process (the compositor and the software
  raster of the GPU process count too), in % of one core;
- how many frames the page drew (``yolo.draws``) and how many state frames came.

The states: waiting for the first touch; playing (the idle behaviour's light going on and
off); held and dragged by the mouse; paused; stopped (after STOP). ``--page-js`` serves
another ``app.js`` in place of the page's own (``git show 18659b8:src/yolo_robot/web/
static/app.js > /tmp/old.js``: the page that redrew every frame). Figures are printed,
never asserted: the target is under 10 % of a core at rest.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from web_panel import start_sim
from yolo_robot.testing import CHROMIUM, CHROMIUM_ARGS

TICKS = os.sysconf("SC_CLK_TCK")


def chromium_cpu() -> dict[str, float]:
    """CPU seconds of each chromium process this benchmark started, by its type (browser,
    renderer, gpu-process...): other people's chromiums on the machine do not count."""
    procs: dict[int, tuple[int, list[bytes], float]] = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            # a renderer rewrites its title: the arguments joined by spaces, not NULs
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").split()
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        cpu = (int(fields[11]) + int(fields[12])) / TICKS  # utime + stime
        procs[int(d.name)] = (int(fields[1]), cmd, cpu)
    mine = os.getpid()

    def ours(pid: int) -> bool:
        for _ in range(20):
            if pid == mine:
                return True
            if pid not in procs:
                return False
            pid = procs[pid][0]
        return False

    out: dict[str, float] = {}
    for pid, (_, cmd, cpu) in procs.items():
        if cmd and cmd[0].endswith((b"chromium", b"chrome")) and ours(pid):
            kind = next((a[7:].decode() for a in cmd if a.startswith(b"--type=")), "browser")
            out[kind] = out.get(kind, 0.0) + cpu
    return out


def task_seconds(cdp: Any) -> float:
    metrics = cdp.send("Performance.getMetrics")["metrics"]
    return float(next(m["value"] for m in metrics if m["name"] == "TaskDuration"))


def measure(page: Any, cdp: Any, name: str, seconds: float, during: Any = None) -> None:
    """Print the page's CPU over ``seconds`` of wall time (``during``: what a hand does)."""
    task0, cpu0 = task_seconds(cdp), chromium_cpu()
    draws0, frames0 = page.evaluate("[yolo.draws, yolo.frames]")
    t0 = time.monotonic()
    if during is not None:
        during(seconds)
    else:
        page.wait_for_timeout(seconds * 1000)
    wall = time.monotonic() - t0
    task1, cpu1 = task_seconds(cdp), chromium_cpu()
    draws1, frames1 = page.evaluate("[yolo.draws, yolo.frames]")
    renderer = cpu1.get("renderer", 0.0) - cpu0.get("renderer", 0.0)
    every = sum(cpu1.values()) - sum(cpu0.values())
    print(
        f"{name:<22} main thread {100 * (task1 - task0) / wall:5.1f} %"
        f"   renderer {100 * renderer / wall:5.1f} %   all chromium {100 * every / wall:5.1f} %"
        f"   drew {draws1 - draws0:4d} frames, {frames1 - frames0:4d} states in {wall:.1f} s",
        flush=True,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="per state (default 10)")
    parser.add_argument("--size", default="1280x800", help="the viewport (default 1280x800)")
    parser.add_argument("--page-js", type=Path, help="serve this app.js instead of the page's")
    args = parser.parse_args()
    if not CHROMIUM.exists():
        sys.exit(f"{CHROMIUM} is not installed (apt-get install -y chromium)")
    if not (args.seconds > 0 and math.isfinite(args.seconds)):
        sys.exit("--seconds must be a positive number")
    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        sys.exit(f"--size {args.size!r}: write it as WIDTHxHEIGHT, e.g. 1280x800")
    old_js = args.page_js.read_text(encoding="utf-8") if args.page_js else None
    from playwright.sync_api import sync_playwright

    proc, url = start_sim()
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": width, "height": height}, bypass_csp=True)
            if old_js is not None:
                page.route(
                    "**/static/app.js",
                    lambda route: route.fulfill(body=old_js, content_type="text/javascript"),
                )
            page.goto(url)
            page.wait_for_function("window.yolo && yolo.config && yolo.state && yolo.frames > 2")
            page.evaluate("yolo.draws = yolo.draws || 0")  # an older page does not count
            cdp = page.context.new_cdp_session(page)
            cdp.send("Performance.enable", {"timeDomain": "threadTicks"})
            print(f"the panel at {width}x{height}, {args.seconds:g} s per state, {url}")
            page.wait_for_timeout(1000)
            measure(page, cdp, "waiting for a touch", args.seconds)
            pos = page.evaluate("yolo.robotClientPos()")
            page.mouse.move(pos["x"], pos["y"])
            page.mouse.down()
            page.wait_for_function("yolo.state.held")
            page.mouse.up()
            page.wait_for_function("!yolo.state.held")
            page.wait_for_timeout(8000)  # the hello is over, the idle light blinks
            measure(page, cdp, "playing (idle light)", args.seconds)

            def drag(seconds: float) -> None:
                p = page.evaluate("yolo.robotClientPos()")
                page.mouse.move(p["x"], p["y"])
                page.mouse.down()
                t0 = time.monotonic()
                k = 0
                while time.monotonic() - t0 < seconds:
                    k += 1
                    angle = k / 20
                    page.mouse.move(p["x"] + 60 * math.cos(angle), p["y"] + 60 * math.sin(angle))
                    page.wait_for_timeout(16)
                page.mouse.up()

            measure(page, cdp, "held and dragged", args.seconds, during=drag)
            page.click("#pause")
            page.wait_for_function("yolo.state.paused")
            page.wait_for_timeout(500)
            measure(page, cdp, "paused", args.seconds)
            page.click("#pause")
            page.click("#stop")
            page.wait_for_function("yolo.state.status === 'ended'")
            page.wait_for_timeout(500)
            measure(page, cdp, "stopped (after STOP)", args.seconds)
            browser.close()
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


if __name__ == "__main__":
    main()
