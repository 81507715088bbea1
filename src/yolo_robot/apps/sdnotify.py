"""systemd's notify protocol (sd_notify(3)), without a library: a few datagrams.

Under ``Type=notify`` systemd sets ``NOTIFY_SOCKET`` (a path, or ``@name`` in the abstract
namespace) and, with ``WatchdogSec=``, ``WATCHDOG_USEC`` (and ``WATCHDOG_PID``). The robot
sends ``READY=1`` once its body is open and ``WATCHDOG=1`` from the control loop's own
ticks, so a loop that hangs (stuck holding the GIL, inside a driver call, in swap) stops
the pings and systemd kills the process; ``ExecStopPost`` then stops the motors. Outside
systemd nothing is set and every call here does nothing.
"""

from __future__ import annotations

import logging
import os
import socket
import time
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["SdNotifier"]

log = logging.getLogger(__name__)


class SdNotifier:
    """Sends notify messages to systemd; never raises (a lost ping is systemd's to judge)."""

    def __init__(
        self,
        environ: Mapping[str, str] | None = None,
        *,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        env = os.environ if environ is None else environ
        self.clock = clock
        raw = env.get("NOTIFY_SOCKET", "")
        #: Where the datagrams go (an abstract address starts with a NUL byte), or None.
        self.address: str | None = None
        if raw.startswith("@"):
            self.address = "\0" + raw[1:]
        elif raw.startswith("/"):
            self.address = raw
        #: Seconds between watchdog pings (a third of WatchdogSec=), or None: no watchdog.
        self.interval: float | None = None
        usec, pid = env.get("WATCHDOG_USEC", ""), env.get("WATCHDOG_PID", "")
        if usec.isdigit() and int(usec) > 0 and (not pid or pid == str(os.getpid())):
            self.interval = int(usec) / 1e6 / 3
        self._sock: socket.socket | None = None
        self._last_ping = float("-inf")
        self._ready = False
        self._warned = False

    @property
    def enabled(self) -> bool:
        return self.address is not None

    def notify(self, message: str) -> bool:
        """Send one message (``KEY=value`` lines); True if it was sent."""
        if self.address is None:
            return False
        try:
            if self._sock is None:
                sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM | socket.SOCK_CLOEXEC)
                # Never block the control loop: a full queue loses this ping, not a tick.
                sock.setblocking(False)
                self._sock = sock
            self._sock.sendto(message.encode("utf-8"), self.address)
        except OSError as exc:
            if not self._warned:
                log.warning("cannot notify systemd (%s): %s", self.address.lstrip("\0"), exc)
                self._warned = True
            return False
        return True

    def ready(self, status: str = "") -> None:
        """The body is open and the loop runs: systemd may consider the service started."""
        if not self._ready:
            self._ready = True
            self.notify("READY=1" + (f"\nSTATUS={status}" if status else ""))
            self._last_ping = self.clock()

    def tick(self) -> None:
        """Called every control tick; pings the watchdog at most every ``interval``."""
        if self.interval is None:
            return
        now = self.clock()
        if now - self._last_ping >= self.interval:
            self._last_ping = now
            self.notify("WATCHDOG=1")

    def on_tick(self, *_: Any) -> None:
        """A session tick listener: the first tick means the body is open (READY=1)."""
        if not self._ready:
            self.ready("running")
        self.tick()

    def stopping(self) -> None:
        self.notify("STOPPING=1")

    def close(self) -> None:
        sock, self._sock = self._sock, None
        if sock is not None:
            sock.close()
