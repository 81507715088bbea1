"""The optical (mouse) sensor through evdev: non-blocking, and it survives unplugging.

The device is chosen by path or name from the config, else the first device with relative
X and Y axes (preferring one that also has a mouse button, as the original's BTN_MOUSE
rule). Reads never block: evdev opens devices non-blocking and an empty queue raises
``BlockingIOError``. When a read fails (ENODEV after an unplug) the sensor logs it, reports
``available = False``, reads (0, 0), and looks for the device again every
``rescan_seconds`` until it is back.

How devices are listed and opened is passed in (default: ``evdev.list_devices`` and
``evdev.InputDevice``), so tests use fake devices and need no ``/dev/uinput``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, Protocol

from yolo_robot.body.base import OpticalSensor
from yolo_robot.body.config import OpticalConfig
from yolo_robot.events import EventType

__all__ = [
    "BTN_MOUSE",
    "EV_KEY",
    "EV_REL",
    "REL_X",
    "REL_Y",
    "SYN_DROPPED",
    "SYN_REPORT",
    "EvdevOptical",
    "InputDevice",
]

log = logging.getLogger(__name__)

# Linux input event codes (linux/input-event-codes.h): kernel ABI, the same as evdev.ecodes.
EV_SYN, EV_KEY, EV_REL = 0, 1, 2
SYN_REPORT, SYN_DROPPED = 0, 3
#: Reads per tick at most (64 events each): a flooding device cannot hold the loop.
_MAX_READS = 32
REL_X, REL_Y = 0, 1
BTN_MOUSE = 0x110


class InputDevice(Protocol):
    """The part of ``evdev.InputDevice`` the sensor uses."""

    @property
    def path(self) -> str | bytes: ...

    @property
    def name(self) -> str: ...

    def capabilities(self) -> Mapping[int, Sequence[Any]]: ...

    def read(self) -> Iterable[Any]: ...

    def grab(self) -> None: ...

    def close(self) -> None: ...


def _list_devices() -> list[str]:
    import evdev

    return list(evdev.list_devices())


def _open_device(path: str) -> InputDevice:
    import evdev

    dev: InputDevice = evdev.InputDevice(path)
    return dev


def _codes(caps: Mapping[int, Sequence[Any]], kind: int) -> set[int]:
    # capabilities() lists plain codes, or (code, AbsInfo) pairs for absolute axes.
    return {c[0] if isinstance(c, tuple) else int(c) for c in caps.get(kind, ())}


def is_pointer(dev: InputDevice) -> bool:
    """Does the device report relative X and Y motion?"""
    return {REL_X, REL_Y} <= _codes(dev.capabilities(), EV_REL)


class EvdevOptical(OpticalSensor):
    def __init__(
        self,
        config: OpticalConfig,
        *,
        list_devices: Callable[[], Sequence[str]] | None = None,
        open_device: Callable[[str], InputDevice] | None = None,
        clock: Callable[[], float] = time.monotonic,
        background: bool = False,
    ) -> None:
        """``background``: look for a missing sensor in a helper thread, so that listing and
        opening input devices never makes a control tick late (the robot sets it; tests
        scan in line, deterministically)."""
        self.config = config
        self.list_devices = list_devices or _list_devices
        self.open_device = open_device or _open_device
        self.clock = clock
        self.background = background
        self._dev: InputDevice | None = None
        self._next_scan = float("-inf")
        self._warned_missing = False
        self._found: InputDevice | None = None
        self._searching: threading.Thread | None = None
        #: Counts of the report being read (committed at its SYN_REPORT).
        self._pending = [0, 0]
        self._dropping = False
        #: How often the kernel said it dropped events (SYN_DROPPED).
        self.dropped = 0
        self._denied: set[str] = set()
        self._warned_denied = False
        #: When the sensor was lost (this clock), while it is missing: for ``sensor_back``.
        self._lost_at: float | None = None

    @property
    def available(self) -> bool:
        return self._dev is not None

    @property
    def device_name(self) -> str | None:
        return None if self._dev is None else f"{self._dev.name} ({os.fsdecode(self._dev.path)})"

    def open(self) -> None:
        """Look for the sensor now; a missing sensor is logged, not an error."""
        self._next_scan = float("-inf")
        self._scan(in_line=True)
        if self._dev is None:
            self._lost("not found when the session started")

    def read_motion(self) -> tuple[int, int]:
        """Every motion queued since the last tick, in the robot's frame.

        python-evdev reads at most 64 events per ``read`` (``device_read_many``) and a
        1 kHz mouse sends about 60 per 20 ms tick, so reads repeat until the queue is
        empty (``BlockingIOError``). Counts are taken per report (at ``SYN_REPORT``); after
        ``SYN_DROPPED`` (the kernel's buffer overflowed) the events up to and including the
        next ``SYN_REPORT`` are discarded, as the kernel's evdev documentation says.
        """
        if self._dev is None:
            self._scan()
            if self._dev is None:
                return (0, 0)
        dx = dy = 0
        dropped = self.dropped
        try:
            for _ in range(_MAX_READS):
                for ev in self._dev.read():
                    if ev.type == EV_REL and not self._dropping:
                        if ev.code == REL_X:
                            self._pending[0] += ev.value
                        elif ev.code == REL_Y:
                            self._pending[1] += ev.value
                    elif ev.type == EV_SYN:
                        if ev.code == SYN_REPORT:
                            if not self._dropping:
                                dx += self._pending[0]
                                dy += self._pending[1]
                            self._pending = [0, 0]
                            self._dropping = False
                        elif ev.code == SYN_DROPPED:
                            self._pending = [0, 0]
                            self._dropping = True
                            self.dropped += 1
                            if self.dropped == 1:
                                log.warning("optical sensor: events dropped by the kernel (late)")
        except BlockingIOError:
            pass  # the queue is empty: the usual end of a tick's reading
        except OSError as exc:
            log.warning(
                "optical sensor %s lost (%s); running without shapes until it is back",
                self.device_name,
                exc.strerror or exc,
            )
            self._drop()
            self._next_scan = self.clock() + self.config.rescan_seconds
            self._lost(exc.strerror or str(exc))
        if self.dropped > dropped:
            self.note_fault(EventType.SENSOR_DROPPED, "optical", count=self.dropped - dropped)
        return self.config.to_robot(dx, dy)

    def _lost(self, reason: str) -> None:
        self._lost_at = self.clock()
        self.note_fault(EventType.SENSOR_LOST, "optical", reason=reason)

    def _drop(self) -> None:
        self._pending = [0, 0]
        self._dropping = False
        dev, self._dev = self._dev, None
        if dev is not None:
            with contextlib.suppress(OSError):
                dev.close()

    def _scan(self, in_line: bool = False) -> None:
        found, self._found = self._found, None
        if found is not None:
            self._use(found)
            return
        now = self.clock()
        if now < self._next_scan:
            return
        self._next_scan = now + self.config.rescan_seconds
        if self.background and not in_line:
            if self._searching is None or not self._searching.is_alive():
                self._searching = threading.Thread(
                    target=self._search, name="yolo-optical-scan", daemon=True
                )
                self._searching.start()
            return
        dev = self._find()
        if dev is None:
            self._missing()
            return
        self._use(dev)

    def _search(self) -> None:
        """The helper thread: find the sensor; the loop takes it up at its next read."""
        dev = self._find()
        if dev is None:
            self._missing()
        else:
            self._found = dev

    def _missing(self) -> None:
        if not self._warned_missing:
            want = self.config.device or "a device with relative X/Y axes"
            log.warning("optical sensor not found (%s); will keep looking", want)
            self._warned_missing = True

    def _use(self, dev: InputDevice) -> None:
        if self.config.grab:
            try:
                dev.grab()
            except OSError as exc:
                log.warning("could not grab %s: %s", dev.path, exc)
        self._dev = dev
        self._warned_missing = False
        log.info("optical sensor: %s", self.device_name)
        if self._lost_at is not None:
            lost = max(0.0, self.clock() - self._lost_at)
            self._lost_at = None
            self.note_fault(
                EventType.SENSOR_BACK, "optical", name=dev.name, lost_seconds=round(lost, 3)
            )

    def _find(self) -> InputDevice | None:
        want = self.config.device
        if want.startswith("/"):
            return self._try_open(want)
        try:
            paths = list(self.list_devices())
        except OSError as exc:
            log.warning("cannot list input devices: %s", exc)
            return None
        candidates: list[InputDevice] = []
        denied = 0
        for path in paths:
            dev = self._try_open(path)
            if dev is not None:
                candidates.append(dev)
            elif path in self._denied:
                denied += 1
        if paths and denied == len(paths) and not self._warned_denied:
            log.warning(
                "optical sensor: none of %d input devices (%s ...) can be opened: "
                "permission: add the user to the input group (sudo adduser $USER input, "
                "then log in again)",
                len(paths),
                paths[0],
            )
            self._warned_denied = True
        chosen = self._choose(candidates)
        for dev in candidates:
            if dev is not chosen:
                dev.close()
        return chosen

    def _try_open(self, path: str) -> InputDevice | None:
        try:
            dev = self.open_device(path)
        except PermissionError as exc:
            self._denied.add(path)
            log.debug("cannot open %s: %s", path, exc)
            return None
        except OSError as exc:
            log.debug("cannot open %s: %s", path, exc)
            return None
        self._denied.discard(path)
        return dev

    def _choose(self, devices: Sequence[InputDevice]) -> InputDevice | None:
        want = self.config.device
        if want:
            for dev in devices:
                if dev.name == want:
                    return dev
            for dev in devices:
                if want.lower() in dev.name.lower():
                    return dev
            return None
        pointers = [d for d in devices if is_pointer(d)]
        for dev in pointers:
            if BTN_MOUSE in _codes(dev.capabilities(), EV_KEY):
                return dev
        return pointers[0] if pointers else None

    def close(self) -> None:
        self._drop()
