"""The hardware boundary: four small device interfaces and the body that bundles them.

Every implementation (the Raspberry Pi drivers, the simulated floor, the fake for tests)
provides these. Devices are built from what is passed in (pins, a device path, a simulated
world), and nothing touches hardware until ``open()``; every device has ``open()`` and
``close()`` (no-ops where there is nothing to claim), a wrapper forwards them to the
device it wraps, and a `Body` opens its four together (all or none) and is a
context manager. The session calls ``advance`` once a tick so simulated devices can move
their world forward, and ``safe_stop`` on every exit.
"""

from __future__ import annotations

import contextlib
import logging
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from types import TracebackType
from typing import ClassVar

from yolo_robot.color import OFF, LightState
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import STOP, WheelCommand

__all__ = ["Body", "Device", "Fault", "Lights", "OpticalSensor", "TouchSensor", "Wheels"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Fault:
    """A hardware fault a device noticed, for the session log (not only for stderr).

    ``kind`` is the log's event type for it (``sensor_lost``, ``sensor_back``,
    ``sensor_dropped``, ``device_error``), ``device`` the part (``optical``, ``lights``…),
    ``detail`` the event's other fields. The session takes them every tick.
    """

    kind: str
    device: str
    detail: dict[str, object] = field(default_factory=dict)


#: How many faults any device has noted in this process: a body looks at its devices only
#: when this moved since it last did (every tick, so the common case costs one compare). A
#: watchdog thread may note one at any time; a lost ``+=`` still moves the count.
_faults_noted = [0]


class Device(ABC):
    """What every part of a body can do: claim its hardware, and release it, and tell the
    session of the faults it met (`take_faults`)."""

    _faults: list[Fault]

    def take_faults(self) -> list[Fault]:
        """The faults noticed since the last call (a wrapper adds its inner device's)."""
        own = vars(self)
        faults: list[Fault] | None = own.get("_faults")  # never a wrapped device's
        inner = own.get("inner")
        if not faults and inner is None:  # every tick, for every device: the common case
            return []
        out = []
        while faults:  # pop, not copy-and-clear: a watchdog thread may be adding one
            out.append(faults.pop(0))
        if isinstance(inner, Device):
            out += inner.take_faults()
        return out

    def note_fault(self, kind: str, device: str, **detail: object) -> None:
        """Keep a fault for the session's next tick."""
        faults: list[Fault] | None = vars(self).get("_faults")
        if faults is None:
            faults = []
            self._faults = faults
        faults.append(Fault(kind, device, dict(detail)))
        _faults_noted[0] += 1  # after the append: a body that sees the count sees the fault

    def open(self) -> None:  # noqa: B027 - optional: most devices claim nothing
        """Claim pins, files or threads; raise `HardwareError` naming what failed."""

    def close(self) -> None:  # noqa: B027 - optional: most devices claim nothing
        """Release what ``open`` claimed; safe to call twice, or without ``open``."""


class TouchSensor(Device):
    """The capacitive touch sensor: is the child holding the robot?"""

    @abstractmethod
    def is_touched(self) -> bool: ...


class OpticalSensor(Device):
    """The optical (mouse) sensor under the robot: relative motion in sensor counts."""

    @abstractmethod
    def read_motion(self) -> tuple[int, int]:
        """Counts (dx, dy) moved since the previous call; never blocks."""

    @property
    def available(self) -> bool:
        """False while the sensor is missing (unplugged); reads then return (0, 0)."""
        return True


class Wheels(Device):
    """The three omni wheels, driven by duty cycles and direction pins."""

    @abstractmethod
    def drive(self, command: WheelCommand) -> None: ...

    def stop(self) -> None:
        self.drive(STOP)


class Lights(Device):
    """The LED jewel: all pixels one colour, at one brightness."""

    @abstractmethod
    def show(self, state: LightState) -> None: ...

    def off(self) -> None:
        self.show(OFF)


@dataclass
class Body:
    """The robot: the four devices, opened and closed together.

    ``with body:`` opens it and, however the block ends, stops it and closes it.
    """

    touch: TouchSensor
    optical: OpticalSensor
    wheels: Wheels
    lights: Lights
    name: str = "body"
    _opened: list[Device] = field(default_factory=list, init=False, repr=False)
    #: The shipped shape model this body's sensor needs (``shapes.model.SHIPPED_MODELS``):
    #: a hand on a screen or a simulated child draws like ``gesture``'s synthetic traces;
    #: the real robot's sensor on a floor sees what ``robot``'s dev traces saw.
    shapes_model: ClassVar[str] = "gesture"

    @property
    def devices(self) -> tuple[Device, ...]:
        """The parts in the order they are opened (the optical sensor last: it never
        fails, the robot runs without shapes until one is plugged in)."""
        return (self.touch, self.wheels, self.lights, self.optical)

    def open(self) -> None:
        """Claim every device; on any failure release what was claimed and say what failed
        (every device's problem at once)."""
        if self._opened:
            return
        opened: list[Device] = []
        problems: list[str] = []
        try:
            for device in self.devices:
                try:
                    device.open()
                except HardwareError as exc:
                    problems.append(str(exc))
                else:
                    opened.append(device)
        except BaseException:
            _close_all(opened)
            raise
        if problems:
            _close_all(opened)
            raise HardwareError("cannot start the robot's hardware:\n  " + "\n  ".join(problems))
        self._opened = opened

    def advance(self, now: float) -> None:
        """Move simulated devices to session time ``now``; real hardware ignores it."""

    def describe(self) -> dict[str, object]:
        """What a reviewer needs to know of this body (a robot: its model, its drivers)."""
        return {}

    def take_faults(self) -> list[Fault]:
        """Every device's faults since the last call, in the order the devices open."""
        noted = _faults_noted[0]
        if noted == self.__dict__.get("_faults_seen", 0):
            return []
        self._faults_seen = noted  # before taking: one noted meanwhile waits for the next tick
        out: list[Fault] = []
        for device in self.devices:
            found = device.take_faults()
            if found:
                out += found
        return out

    def safe_stop(self) -> None:
        """Stop all motors and turn the lights off; must never raise.

        Called on every exit path, so it tries each device even if another fails.
        """
        for action in (self.wheels.stop, self.lights.off):
            with contextlib.suppress(Exception):  # the stop must reach every device
                action()

    def close(self) -> None:
        """Stop, then release the hardware (each device even if another fails)."""
        self.safe_stop()
        opened, self._opened = self._opened, []
        _close_all(opened)

    def __enter__(self) -> Body:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _close_all(devices: list[Device]) -> None:
    """Close in reverse order of opening; a failure is logged, the others still close."""
    for device in reversed(devices):
        try:
            device.close()
        except Exception:
            log.exception("error while releasing the robot's hardware")
