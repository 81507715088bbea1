"""A wheel watchdog: if the control loop stops driving the wheels, stop them.

The session drives the wheels every tick (default 50 Hz). If more than ``timeout`` seconds
(default 0.2) pass without a ``drive`` while the wheels are moving — the loop hung, a
behaviour blocked, the process is stuck in a long GC or swap — a background thread stops
them. The thread never waits for the control loop: it only tries the lock, and a loop that
holds the lock is by definition not stalled. The next ``drive`` resumes normally.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable

from yolo_robot.body.base import Wheels
from yolo_robot.events import EventType
from yolo_robot.kinematics import WheelCommand

__all__ = ["WatchdogWheels"]

log = logging.getLogger(__name__)


class WatchdogWheels(Wheels):
    def __init__(
        self,
        inner: Wheels,
        timeout: float = 0.2,
        *,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.inner = inner
        self.timeout = timeout
        self.clock = clock
        # Re-entrant: a signal handler in the main thread may stop the wheels mid-drive.
        self._lock = threading.RLock()
        self._last = clock()
        self._moving = False
        self._stalled = False
        self.trips = 0
        self._thread: threading.Thread | None = None
        self._quit = threading.Event()

    def drive(self, command: WheelCommand) -> None:
        with self._lock:
            self.inner.drive(command)
            self._last = self.clock()
            self._moving = not command.is_stopped
            if self._stalled:
                log.info("control loop is back; wheels driven again")
                self._stalled = False

    def stop(self) -> None:
        """Stop now, even if another thread is stuck inside ``drive`` holding the lock."""
        got = self._lock.acquire(timeout=0.05)
        try:
            self.inner.stop()
            self._moving = False
        finally:
            if got:
                self._lock.release()

    def check(self) -> bool:
        """Stop the wheels if they move and were not driven in time; True if it stopped them.

        Called by the thread; tests call it directly with a fake clock.
        """
        if not self._lock.acquire(blocking=False):
            return False  # the loop is inside drive() right now: it is alive
        try:
            late = self.clock() - self._last
            if not self._moving or late <= self.timeout:
                return False
            try:
                self.inner.stop()
            finally:
                self._moving = False
                self._stalled = True
                self.trips += 1
            log.warning("wheels stopped by the watchdog: no drive for %.0f ms", late * 1000)
            self.note_fault(
                EventType.DEVICE_ERROR,
                "wheels",
                error=f"stopped by the watchdog: no drive for {late * 1000:.0f} ms",
                then="driven again at the next tick",
            )
            return True
        finally:
            self._lock.release()

    def open(self) -> None:
        """Open the wheels it guards, then start watching them."""
        self.inner.open()
        self.start()

    def start(self) -> None:
        """Start the watchdog thread (a daemon: it never keeps the process alive)."""
        if self._thread is not None:
            return
        self._quit.clear()
        self._last = self.clock()
        self._thread = threading.Thread(target=self._run, name="wheel-watchdog", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        period = self.timeout / 4
        while not self._quit.wait(period):
            try:
                self.check()
            except Exception:
                log.exception("watchdog could not stop the wheels")

    def close(self) -> None:
        """Stop the thread, then close the wheels it guards (the body stopped them)."""
        self._quit.set()
        thread, self._thread = self._thread, None
        if thread is not None:
            thread.join(timeout=1.0)
        self.inner.close()
