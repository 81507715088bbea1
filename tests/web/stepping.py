"""Stepping a panel's session in exact time: the test says how much wall time passes, and
waits (however long the machine takes) until the loop has run every tick due by then."""

from __future__ import annotations

import time

from yolo_robot.clock import ManualTime
from yolo_robot.web.controller import PanelController

#: The loop's tick at the panel's default rate (50 Hz).
TICK = 0.02


def settle(controller: PanelController) -> None:
    """Wait until the loop has run every tick due at the wall time now (and at least one)."""
    live = controller._live  # the running session and its clock (a test's view)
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
