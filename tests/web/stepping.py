"""Stepping a panel's session in exact time: the test says how much wall time passes, and
waits (however long the machine takes) until the loop has run every tick due by then."""

from __future__ import annotations

import itertools
import math
import time

from yolo_robot.clock import AdjustableClock, ManualTime
from yolo_robot.web.controller import ClockFactory, PanelController

#: The loop's tick at the panel's default rate (50 Hz).
TICK = 0.02


def clocks_on(wall: ManualTime) -> ClockFactory:
    """A panel's clock factory whose clocks run on ``wall`` (a real robot's panel too)."""
    return lambda speed, paused: AdjustableClock(speed, paused=paused, wall=wall)


def settle(controller: PanelController) -> None:
    """Wait until the loop has run every tick due at the wall time now (and at least one)."""
    live = controller.live  # the running session and its clock
    assert live is not None
    deadline = time.monotonic() + 30.0  # only a stuck loop takes this long
    while live.thread.alive:
        # After tick n the loop's count is n + 1 and its next tick is due at (n + 1) / rate:
        # settled when that one is not due yet (the loop's own arithmetic, no tolerance).
        ticks = live.session.ticks
        if ticks >= 1 and live.clock.now() < ticks / controller.rate:
            return
        if time.monotonic() > deadline:
            raise AssertionError("the session loop did not run the ticks due")
        time.sleep(0.0005)


def run_for(controller: PanelController, wall: ManualTime, seconds: float) -> None:
    """``seconds`` of wall time pass tick by tick (at 1x, as much session time); each tick
    runs what was called before it (``hold``, ``move``, ``release``), so a drawing made of
    calls between steps reaches the session at the same ticks on every run."""
    settle(controller)
    for _ in range(max(1, round(seconds / TICK))):
        wall.advance(TICK)
        settle(controller)


def draw(
    controller: PanelController,
    wall: ManualTime,
    path: list[tuple[float, float]],
    *,
    px_per_metre: float,
    seconds: float,
) -> None:
    """Hold the robot, move it along ``path`` (page pixels, y down) over ``seconds`` as the
    page sends it (one ``move`` per tick, in sensor counts), pause, and let go."""
    cpm = controller.config()["counts_per_metre"]
    controller.hold()
    run_for(controller, wall, 0.1)
    ticks = max(1, round(seconds / TICK))
    x0, y0 = path[0]
    sent = (0.0, 0.0)
    for k in range(1, ticks + 1):
        # where the pointer is after k ticks: along the path by its length, at a steady pace
        x, y = _along(path, k / ticks)
        want = ((x - x0) / px_per_metre * cpm, -(y - y0) / px_per_metre * cpm)
        controller.move(want[0] - sent[0], want[1] - sent[1])
        sent = want
        run_for(controller, wall, TICK)
    run_for(controller, wall, 0.2)
    controller.release()
    run_for(controller, wall, TICK)


def _along(path: list[tuple[float, float]], f: float) -> tuple[float, float]:
    """The point a fraction ``f`` of the way along ``path`` by length."""
    lengths = [math.dist(a, b) for a, b in itertools.pairwise(path)]
    goal = f * sum(lengths)
    for (a, b), n in zip(itertools.pairwise(path), lengths, strict=True):
        if goal <= n and n > 0:
            u = goal / n
            return (a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u)
        goal -= n
    return path[-1]
