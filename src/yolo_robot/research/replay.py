"""Replay a recorded session in time: for the terminal here, for the web panel later.

``replay_timed`` is the reusable part: it yields each event with its session time, waiting
(through an injectable ``sleep``) until it is due at the chosen speed, so the web panel can
stream the same events to a browser that the command prints.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from yolo_robot.log import read_log

__all__ = ["replay", "replay_timed"]


def replay_timed(
    records: Iterable[dict[str, Any]],
    *,
    speed: float = 1.0,
    fast: bool = False,
    sleep: Callable[[float], None] = time.sleep,
    clock: Callable[[], float] = time.monotonic,
) -> Iterator[dict[str, Any]]:
    """Yield events when they are due (session time / speed after the first); at once if fast."""
    if not speed > 0:
        raise ValueError("replay speed must be > 0")
    start: float | None = None
    for r in records:
        t = r.get("t", 0.0)
        t = float(t) if isinstance(t, int | float) else 0.0
        if not fast:
            if start is None:
                start = clock() - t / speed
            delay = start + t / speed - clock()
            if delay > 0:
                sleep(delay)
        yield r


def replay(
    log: Path | Iterable[dict[str, Any]],
    emit: Callable[[dict[str, Any]], None],
    *,
    speed: float = 1.0,
    fast: bool = False,
    sleep: Callable[[float], None] = time.sleep,
) -> int:
    """Send each event of ``log`` to ``emit`` in time; returns how many were replayed."""
    records = read_log(log) if isinstance(log, Path) else log
    n = 0
    for r in replay_timed(records, speed=speed, fast=fast, sleep=sleep):
        emit(r)
        n += 1
    return n
