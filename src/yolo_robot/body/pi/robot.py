"""The real robot's body: the four Pi drivers, a wheel watchdog, opened and closed together."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal

from yolo_robot.body.base import Body, Lights
from yolo_robot.body.claimed import runtime_dir, write_claimed
from yolo_robot.body.config import LightsConfig, RobotConfig
from yolo_robot.body.pi.gpio import GpioTouch, GpioWheels
from yolo_robot.body.pi.lights import NeoPixelLights, PixelStrip
from yolo_robot.body.pi.optical import EvdevOptical, InputDevice
from yolo_robot.body.watchdog import WatchdogWheels
from yolo_robot.color import LightState
from yolo_robot.errors import HardwareError
from yolo_robot.events import EventType

__all__ = ["OptionalLights", "PiBody", "build_pi_body"]

log = logging.getLogger(__name__)


class OptionalLights(Lights):
    """Lights the robot can run without: if they cannot start, a warning, and it runs dark.

    A child's robot that moves but stays dark is better than none; ``lights.required``
    in the config says otherwise (then the plain driver is used and its error stops the
    start). Everything else is the inner driver's.
    """

    def __init__(self, inner: Lights) -> None:
        self.inner = inner
        self.working = False
        #: Why the lights did not start (for the self-test's table), or None.
        self.problem: str | None = None

    def open(self) -> None:
        try:
            self.inner.open()
        except HardwareError as exc:
            log.warning("%s; running without lights (lights.required = false)", exc)
            self.working, self.problem = False, str(exc)
            self.note_fault(EventType.DEVICE_ERROR, "lights", error=str(exc), then="running dark")
        else:
            self.working, self.problem = True, None

    def show(self, state: LightState) -> None:
        if not self.working:
            return
        try:
            self.inner.show(state)
        except (HardwareError, OSError, RuntimeError, ValueError) as exc:
            log.warning("lights failed (%s); running without lights", exc)
            self.working = False
            error = f"{type(exc).__name__}: {exc}"
            self.note_fault(EventType.DEVICE_ERROR, "lights", error=error, then="running dark")

    def close(self) -> None:
        if self.working:
            self.working = False
            self.inner.close()

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)


@dataclass
class PiBody(Body):
    """A `Body` whose devices hold pins and files between ``open`` and ``close``;
    its wheels are the GPIO driver behind a watchdog, which opens and closes it."""

    name: str = "pi"
    config: RobotConfig = field(default_factory=RobotConfig)
    shapes_model: ClassVar[str] = "robot"
    gpio_wheels: GpioWheels | None = None
    watchdog: WatchdogWheels | None = None
    #: Where to record the pins before claiming them (for ``stop-motors``), or None.
    claimed_dir: Path | None = None

    def open(self) -> None:
        if self.claimed_dir is not None and not self._opened:
            try:
                write_claimed(self.claimed_dir, self.config.wheels, self.config.lights)
            except OSError as exc:  # the robot still runs; stop-motors then reads the config
                log.warning("cannot record the claimed pins in %s: %s", self.claimed_dir, exc)
        super().open()

    def describe(self) -> dict[str, object]:
        """The Pi model (``detect``), the drivers in use and what each found."""
        from yolo_robot.body.pi.detect import detect

        touch = getattr(self.touch, "_dev", None)
        factory = getattr(touch, "pin_factory", None) if touch is not None else None
        lights = getattr(self.lights, "inner", self.lights)
        strip = getattr(lights, "_pixels", None)
        return {
            "model": detect(check_modules=False).model,
            "drivers": {
                "gpio": "gpiozero" + (f" {type(factory).__name__}" if factory else ""),
                "lights": type(strip).__module__ + "." + type(strip).__qualname__
                if strip is not None
                else "none (running dark)",
                "optical": getattr(self.optical, "device_name", None) or "none (not found)",
                "watchdog_ms": self.config.wheels.watchdog_ms if self.watchdog else None,
            },
        }


def build_pi_body(
    config: RobotConfig | None = None,
    *,
    pin_factory: Any = None,
    pixels_factory: Callable[[LightsConfig], PixelStrip] | None = None,
    list_devices: Callable[[], Sequence[str]] | None = None,
    open_device: Callable[[str], InputDevice] | None = None,
    watchdog: bool = True,
    clock: Callable[[], float] = time.monotonic,
    claimed_dir: Path | Literal["runtime"] | None = "runtime",
) -> PiBody:
    """The robot's body from its config; nothing touches hardware until ``open()``.

    Every hardware access can be replaced (gpiozero pin factory, pixel strip, input
    devices), which is how the tests drive it with mock pins and fake devices.
    ``claimed_dir``: where ``open()`` records the pins it claims; by default the service's
    runtime directory (``$RUNTIME_DIRECTORY``, none outside systemd).
    """
    config = config or RobotConfig()
    gpio_wheels = GpioWheels(config.wheels, pin_factory=pin_factory, clock=clock)
    guard = (
        WatchdogWheels(gpio_wheels, config.wheels.watchdog_ms / 1000.0, clock=clock)
        if watchdog
        else None
    )
    lights = NeoPixelLights(config.lights, pixels_factory=pixels_factory)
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
        lights=lights if config.lights.required else OptionalLights(lights),
        config=config,
        gpio_wheels=gpio_wheels,
        watchdog=guard,
        claimed_dir=runtime_dir() if claimed_dir == "runtime" else claimed_dir,
    )
