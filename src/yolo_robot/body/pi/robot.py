"""The real robot's body: the four Pi drivers, a wheel watchdog, opened and closed together."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from yolo_robot.body.base import Body
from yolo_robot.body.config import LightsConfig, RobotConfig
from yolo_robot.body.pi.gpio import GpioTouch, GpioWheels
from yolo_robot.body.pi.lights import NeoPixelLights, PixelStrip
from yolo_robot.body.pi.optical import EvdevOptical, InputDevice
from yolo_robot.body.watchdog import WatchdogWheels
from yolo_robot.errors import HardwareError

__all__ = ["PiBody", "build_pi_body"]

log = logging.getLogger(__name__)


class _Part(Protocol):
    def open(self) -> None: ...

    def close(self) -> None: ...


@dataclass
class PiBody(Body):
    """A :class:`Body` whose devices hold pins and files between ``open`` and ``close``."""

    name: str = "pi"
    config: RobotConfig = field(default_factory=RobotConfig)
    gpio_wheels: GpioWheels | None = None
    watchdog: WatchdogWheels | None = None
    _parts: list[_Part] = field(default_factory=list, repr=False)

    def open(self) -> None:
        """Claim every device; on any failure release what was claimed and say what failed.

        The optical sensor is opened last and never fails: the robot runs without shapes
        until one is plugged in.
        """
        parts: list[_Part] = [self.touch, self.wheels_part, self.lights]  # type: ignore[list-item]
        opened: list[_Part] = []
        problems: list[str] = []
        for part in parts:
            try:
                part.open()
                opened.append(part)
            except HardwareError as exc:
                problems.append(str(exc))
        if problems:
            for part in reversed(opened):
                _quietly(part.close)
            raise HardwareError("cannot start the robot's hardware:\n  " + "\n  ".join(problems))
        self.optical.open()  # type: ignore[attr-defined]
        opened.append(self.optical)  # type: ignore[arg-type]
        self._parts = opened
        if self.watchdog is not None:
            self.watchdog.start()
        super().open()

    @property
    def wheels_part(self) -> GpioWheels:
        assert self.gpio_wheels is not None
        return self.gpio_wheels

    def close(self) -> None:
        self.safe_stop()
        if self.watchdog is not None:
            _quietly(self.watchdog.close)
        for part in reversed(self._parts):
            _quietly(part.close)
        self._parts = []
        super().close()


def _quietly(action: Callable[[], None]) -> None:
    try:
        action()
    except Exception:
        log.exception("error while releasing the robot's hardware")


def build_pi_body(
    config: RobotConfig | None = None,
    *,
    pin_factory: Any = None,
    pixels_factory: Callable[[LightsConfig], PixelStrip] | None = None,
    list_devices: Callable[[], Sequence[str]] | None = None,
    open_device: Callable[[str], InputDevice] | None = None,
    watchdog: bool = True,
    clock: Callable[[], float] = time.monotonic,
) -> PiBody:
    """The robot's body from its config; nothing touches hardware until ``open()``.

    Every hardware access can be replaced (gpiozero pin factory, pixel strip, input
    devices), which is how the tests drive it with mock pins and fake devices.
    """
    config = config or RobotConfig()
    gpio_wheels = GpioWheels(config.wheels, pin_factory=pin_factory)
    guard = (
        WatchdogWheels(gpio_wheels, config.wheels.watchdog_ms / 1000.0, clock=clock)
        if watchdog
        else None
    )
    return PiBody(
        touch=GpioTouch(config.touch, pin_factory=pin_factory),
        optical=EvdevOptical(
            config.optical,
            list_devices=list_devices,
            open_device=open_device,
            clock=clock,
            background=True,
        ),
        wheels=guard if guard is not None else gpio_wheels,
        lights=NeoPixelLights(config.lights, pixels_factory=pixels_factory),
        config=config,
        gpio_wheels=gpio_wheels,
        watchdog=guard,
    )
