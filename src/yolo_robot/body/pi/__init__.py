"""The real robot's drivers: gpiozero (touch, wheels), NeoPixel over Blinka (lights), evdev
(optical sensor).

Importing this package imports none of those libraries: each driver imports its library
when it is opened, so the core installs and tests anywhere (``pip install 'yolo-robot[pi]'``
brings them on the robot). The names below are imported from their modules when first used
(PEP 562), so ``stop-motors`` loads only the two drivers it needs.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# Eager and cheap (a few file reads): the function must win over its module's name.
from yolo_robot.body.pi.detect import Detection, detect

if TYPE_CHECKING:
    from yolo_robot.body.pi.gpio import GpioTouch, GpioWheels
    from yolo_robot.body.pi.lights import (
        NeoPixelLights,
        make_neopixel,
        make_neopixel_spi,
        pixel_values,
    )
    from yolo_robot.body.pi.optical import EvdevOptical
    from yolo_robot.body.pi.robot import PiBody, build_pi_body

_WHERE = {
    "GpioTouch": "gpio",
    "GpioWheels": "gpio",
    "NeoPixelLights": "lights",
    "make_neopixel": "lights",
    "make_neopixel_spi": "lights",
    "pixel_values": "lights",
    "EvdevOptical": "optical",
    "PiBody": "robot",
    "build_pi_body": "robot",
}

__all__ = [
    "Detection",
    "EvdevOptical",
    "GpioTouch",
    "GpioWheels",
    "NeoPixelLights",
    "PiBody",
    "build_pi_body",
    "detect",
    "make_neopixel",
    "make_neopixel_spi",
    "pixel_values",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])
