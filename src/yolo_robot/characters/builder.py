"""Former name of `yolo_robot.characters.serialize` (kept for older imports)."""

from __future__ import annotations

from yolo_robot.characters.serialize import (
    behavior_data,
    character_data,
    character_to_toml,
    every,
    same_character,
)

__all__ = ["behavior_data", "character_data", "character_to_toml", "every", "same_character"]
