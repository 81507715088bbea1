"""The hardware boundary: four small device interfaces and the body that bundles them.

Every implementation (the Raspberry Pi drivers, the simulated floor, the fake for tests)
provides these. Devices are built from what is passed in (pins, a device path, a simulated
world), and nothing touches hardware until ``open()``; the session calls ``advance`` once a
tick so simulated devices can move their world forward, and ``safe_stop`` on every exit.
"""

from __future__ import annotations

import contextlib
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

from yolo_robot.color import OFF, LightState
from yolo_robot.kinematics import STOP, WheelCommand

__all__ = ["Body", "Lights", "OpticalSensor", "TouchSensor", "Wheels"]


class TouchSensor(ABC):
    """The capacitive touch sensor: is the child holding the robot?"""

    @abstractmethod
    def is_touched(self) -> bool: ...


class OpticalSensor(ABC):
    """The optical (mouse) sensor under the robot: relative motion in sensor counts."""

    @abstractmethod
    def read_motion(self) -> tuple[int, int]:
        """Counts (dx, dy) moved since the previous call; never blocks."""

    @property
    def available(self) -> bool:
        """False while the sensor is missing (unplugged); reads then return (0, 0)."""
        return True


class Wheels(ABC):
    """The three omni wheels, driven by duty cycles and direction pins."""

    @abstractmethod
    def drive(self, command: WheelCommand) -> None: ...

    def stop(self) -> None:
        self.drive(STOP)


class Lights(ABC):
    """The LED jewel: all pixels one colour, at one brightness."""

    @abstractmethod
    def show(self, state: LightState) -> None: ...

    def off(self) -> None:
        self.show(OFF)


@dataclass
class Body:
    """The robot: the four devices, opened and closed together."""

    touch: TouchSensor
    optical: OpticalSensor
    wheels: Wheels
    lights: Lights
    name: str = "body"
    _opened: bool = field(default=False, init=False, repr=False)

    def open(self) -> None:
        """Acquire the hardware (pins, devices); a no-op for simulated bodies."""
        self._opened = True

    def advance(self, now: float) -> None:
        """Move simulated devices to session time ``now``; real hardware ignores it."""

    def safe_stop(self) -> None:
        """Stop all motors and turn the lights off; must never raise.

        Called on every exit path, so it tries each device even if another fails.
        """
        for action in (self.wheels.stop, self.lights.off):
            with contextlib.suppress(Exception):  # the stop must reach every device
                action()

    def close(self) -> None:
        """Stop, then release the hardware."""
        self.safe_stop()
        self._opened = False
