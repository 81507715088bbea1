"""The real robot's body: the four Pi drivers, a wheel watchdog, opened and closed together."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from yolo_robot.body.base import Body
from yolo_robot.body.config import LightsConfig, RobotConfig
from yolo_robot.body.pi.gpio import GpioTouch, GpioWheels
from yolo_robot.body.pi.lights import NeoPixelLights, PixelStrip
from yolo_robot.body.pi.optical import EvdevOptical, InputDevice
from yolo_robot.body.watchdog import WatchdogWheels

__all__ = ["PiBody", "build_pi_body"]


@dataclass
class PiBody(Body):
    """A :class:`Body` whose devices hold pins and files between ``open`` and ``close``;
    its wheels are the GPIO driver behind a watchdog, which opens and closes it."""

    name: str = "pi"
    config: RobotConfig = field(default_factory=RobotConfig)
    gpio_wheels: GpioWheels | None = None
    watchdog: WatchdogWheels | None = None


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
    gpio_wheels = GpioWheels(config.wheels, pin_factory=pin_factory, clock=clock)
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
