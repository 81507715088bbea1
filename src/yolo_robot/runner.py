"""Former name of `yolo_robot.launch` (kept so that older scripts still import).

``select`` and ``Selection`` are `env_settings` and
`EnvSettings`: the old names read like ``select(2)`` and a UI
selection, so the module and its names changed; nothing else did.
"""

from __future__ import annotations

from yolo_robot.launch import EnvSettings as Selection
from yolo_robot.launch import Interaction, Simulation, interact, simulate
from yolo_robot.launch import env_settings as select

__all__ = ["Interaction", "Selection", "Simulation", "interact", "select", "simulate"]
