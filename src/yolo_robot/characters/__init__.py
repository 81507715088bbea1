"""Characters: profiles as data, loaded from TOML files and validated."""

from yolo_robot.characters.loader import (
    character_from_mapping,
    find_character,
    list_characters,
    load_character,
    load_character_text,
)
from yolo_robot.characters.model import (
    Character,
    CreativityProfile,
    GeneralProfile,
    PhaseProfile,
    SocialProfile,
)

__all__ = [
    "Character",
    "CreativityProfile",
    "GeneralProfile",
    "PhaseProfile",
    "SocialProfile",
    "character_from_mapping",
    "find_character",
    "list_characters",
    "load_character",
    "load_character_text",
]
