"""Behaviours: light animations and movements as pure functions of elapsed time."""

from yolo_robot.behaviors.base import STILL, Behavior, Motion, Output, StartContext
from yolo_robot.behaviors.composed import Composed
from yolo_robot.behaviors.light import LIGHT_KINDS, Blink, register_light_kind
from yolo_robot.behaviors.motion import MOVEMENTS, Move, register_movement

NOTHING = Composed()

__all__ = [
    "LIGHT_KINDS",
    "MOVEMENTS",
    "NOTHING",
    "STILL",
    "Behavior",
    "Blink",
    "Composed",
    "Motion",
    "Move",
    "Output",
    "StartContext",
    "register_light_kind",
    "register_movement",
]
