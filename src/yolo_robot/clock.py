"""Clocks for the control loop: virtual (as fast as the CPU allows) and real (fixed rate).

The session asks the clock to wait until the time of the next tick. A virtual clock
returns at once, so a nine-minute story runs in a fraction of a second and is bit-for-bit
reproducible; a real clock sleeps until the tick is due (never a busy loop) and reports
how late it woke, so the loop's timing can be measured.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod

__all__ = ["Clock", "RealClock", "VirtualClock"]


class Clock(ABC):
    """Session time in seconds, from 0 at the start of the session."""

    name: str

    @abstractmethod
    def start(self) -> None: ...

    @abstractmethod
    def now(self) -> float: ...

    @abstractmethod
    def wait_until(self, t: float) -> float:
        """Block until session time ``t``; return how late it woke (seconds, ≥ 0)."""


class VirtualClock(Clock):
    name = "virtual"

    def __init__(self) -> None:
        self._now = 0.0

    def start(self) -> None:
        self._now = 0.0

    def now(self) -> float:
        return self._now

    def wait_until(self, t: float) -> float:
        self._now = max(self._now, t)
        return 0.0


class RealClock(Clock):
    """Wall-clock time (monotonic), optionally scaled: ``speed=2`` runs the story twice as fast."""

    name = "real"

    def __init__(self, speed: float = 1.0) -> None:
        if speed <= 0:
            raise ValueError("clock speed must be > 0")
        self.speed = speed
        self._t0 = time.monotonic()

    def start(self) -> None:
        self._t0 = time.monotonic()

    def now(self) -> float:
        return (time.monotonic() - self._t0) * self.speed

    def wait_until(self, t: float) -> float:
        delay = t / self.speed - (time.monotonic() - self._t0)
        if delay > 0:
            time.sleep(delay)
        return max(0.0, self.now() - t) / self.speed
