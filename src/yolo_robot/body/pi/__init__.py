"""The real robot's drivers: gpiozero (touch, wheels), NeoPixel over Blinka (lights), evdev
(optical sensor).

Importing this package imports none of those libraries: each driver imports its library
when it is opened, so the core installs and tests anywhere (``pip install 'yolo-robot[pi]'``
brings them on the robot).
"""

from __future__ import annotations

from yolo_robot.body.pi.detect import Detection, detect
from yolo_robot.body.pi.gpio import GpioTouch, GpioWheels
from yolo_robot.body.pi.lights import NeoPixelLights, make_neopixel, pixel_values
from yolo_robot.body.pi.optical import EvdevOptical
from yolo_robot.body.pi.robot import PiBody, build_pi_body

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
    "pixel_values",
]
