"""Clocks for the control loop: virtual (as fast as the CPU allows) and real (fixed rate).

The session asks the clock to wait until the time of the next tick. A virtual clock
returns at once, so a nine-minute story runs in a fraction of a second and is bit-for-bit
reproducible; a real clock sleeps until the tick is due (never a busy loop) and reports
how late it woke, so the loop's timing can be measured.
"""

from __future__ import annotations

import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable

__all__ = ["AdjustableClock", "Clock", "ManualTime", "RealClock", "VirtualClock"]


class Clock(ABC):
    """Session time in seconds, from 0 at the start of the session."""

    name: str

    @abstractmethod
    def start(self) -> None: ...

    @abstractmethod
    def now(self) -> float: ...

    @abstractmethod
    def wait_until(self, t: float) -> float:
        """Block until session time ``t``; return how late it woke (seconds, ≥ 0).

        Args:
            t: the session time to wait for, in seconds.
        """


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


class ManualTime:
    """Wall time that moves only when told to: tests step the panel's clocks with it.

    An `AdjustableClock` built on it waits without a timeout, is woken by
    `advance` and is never late, so a test says "one and a half seconds pass" and the
    loop runs every tick due by then (none skipped), however slow or loaded the machine is.
    """

    def __init__(self) -> None:
        self._now = 0.0
        self._lock = threading.Lock()
        self._waiters: list[threading.Condition] = []

    def __call__(self) -> float:
        return self._now

    def attach(self, cond: threading.Condition) -> None:
        """Notify ``cond`` whenever time advances (a clock waiting on this time).

        Args:
            cond: the condition a clock waits on.
        """
        with self._lock:
            self._waiters.append(cond)

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` of wall time pass, and wake every clock waiting on it.

        Args:
            seconds: how much wall time passes (≥ 0).
        """
        if not seconds >= 0:
            raise ValueError("time only moves forward")
        with self._lock:
            self._now += seconds
            waiters = list(self._waiters)
        for cond in waiters:
            with cond:
                cond.notify_all()


class AdjustableClock(Clock):
    """A real clock whose speed can change and which can pause, from any thread.

    The web panel needs this: a person watching the simulator wants 1×, 2× or 10× and a
    pause without restarting the story. Session time stays continuous across every change
    (it never jumps), and a paused clock holds the loop in ``wait_until`` without spinning.
    ``interrupt`` lets a waiting loop go at once, so a STOP is seen even while paused.
    ``wall`` replaces the wall clock (tests: a `ManualTime` they step).

    Args:
        speed: session seconds per wall second (> 0).
        paused: start paused.
        wall: the wall clock to follow; None: the machine's (``time.monotonic``).
    """

    name = "real"

    def __init__(
        self, speed: float = 1.0, *, paused: bool = False, wall: ManualTime | None = None
    ) -> None:
        _check_speed(speed)
        self._cond = threading.Condition()
        self._manual = wall
        self._wall: Callable[[], float] = time.monotonic if wall is None else wall
        if wall is not None:
            wall.attach(self._cond)
        self._speed = float(speed)
        self._paused = paused
        self._base_t = 0.0
        self._base_wall = self._wall()
        self._interrupted = False

    def _now(self) -> float:
        if self._paused:
            return self._base_t
        return self._base_t + (self._wall() - self._base_wall) * self._speed

    def _rebase(self) -> None:
        self._base_t = self._now()
        self._base_wall = self._wall()

    def start(self) -> None:
        with self._cond:
            self._base_t = 0.0
            self._base_wall = self._wall()
            self._cond.notify_all()

    def now(self) -> float:
        with self._cond:
            return self._now()

    @property
    def speed(self) -> float:
        return self._speed

    @property
    def paused(self) -> bool:
        return self._paused

    def set_speed(self, speed: float) -> None:
        """Change the speed from now on; session time does not jump.

        Args:
            speed: session seconds per wall second (> 0).
        """
        _check_speed(speed)
        with self._cond:
            self._rebase()
            self._speed = float(speed)
            self._cond.notify_all()

    def pause(self) -> None:
        with self._cond:
            self._rebase()
            self._paused = True
            self._cond.notify_all()

    def resume(self) -> None:
        with self._cond:
            self._rebase()
            self._paused = False
            self._cond.notify_all()

    def interrupt(self) -> None:
        """Make the current (or next) ``wait_until`` return at once, once."""
        with self._cond:
            self._interrupted = True
            self._cond.notify_all()

    def wait_until(self, t: float) -> float:
        with self._cond:
            while True:
                if self._interrupted:
                    self._interrupted = False
                    return 0.0
                now = self._now()
                if now >= t:
                    # stepped time is never late: the loop runs every tick that is due
                    return 0.0 if self._manual is not None else (now - t) / self._speed
                if self._paused or self._manual is not None:
                    self._cond.wait()  # woken by resume, interrupt or ManualTime.advance
                else:
                    self._cond.wait((t - now) / self._speed)


def _check_speed(speed: float) -> None:
    if not (isinstance(speed, int | float) and 0 < speed < float("inf")):
        raise ValueError("clock speed must be a finite number > 0")
