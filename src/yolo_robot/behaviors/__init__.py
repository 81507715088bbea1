"""Behaviours: light animations and movements as pure functions of elapsed time.

``base`` (the interface), ``light`` (blinks), ``motion`` (moves), ``composed`` (parts that
run together), ``echo`` (replays the child's path) and ``sync`` (the video-sync flash).
"""

# Importing registers the ``echo`` movement, so character files can use it.
from yolo_robot.behaviors import echo as echo
from yolo_robot.behaviors.base import STILL, Behavior, Motion, Output, StartContext
from yolo_robot.behaviors.composed import Composed
from yolo_robot.behaviors.light import LIGHT_KINDS, Blink, register_light_kind
from yolo_robot.behaviors.motion import MOVEMENTS, Move, register_movement
from yolo_robot.behaviors.sync import SyncFlash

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
    "SyncFlash",
    "register_light_kind",
    "register_movement",
]
