"""yolo-robot: the mind, simulator and drivers of YOLO, a creativity-stimulating toy robot.

Everything a character author needs is importable from here:

    from yolo_robot import Blink, Character, GeneralProfile, Move, simulate

    hello = Blink("ease_in", "red", "high", 3, 2.0)
    mickey = Character("Mickey", general=GeneralProfile(hello=hello))
    ran = simulate(mickey, "football")

Behaviours are built without any robot, composed with ``+``, and put into the three
profiles of a `Character` — the same thing a TOML character file says
(`load_character`, `character_to_toml`). `interact` runs a character on
the body the environment selects (the robot or the simulator); `Hooks` run your
code on session events. Scripts written for the original YOLO software use
`yolo_robot.compat` instead.

Importing the package costs almost nothing: each name is imported from its module the
first time it is used (PEP 562), so ``yolo-robot --help`` and a module that only wants
``yolo_robot.errors`` never load the engine. The version is written here only (the build
reads it from this file).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.6.0"
#: The shipped character a session opens with when none is named (``sim``, ``simulate``,
#: the panel): made for a first play (characters/data/sunny.toml).
DEFAULT_CHARACTER = "sunny"

if TYPE_CHECKING:
    from yolo_robot.behaviors import (
        LIGHT_KINDS,
        MOVEMENTS,
        NOTHING,
        Behavior,
        Blink,
        Composed,
        Motion,
        Move,
        Output,
        StartContext,
        register_light_kind,
        register_movement,
    )
    from yolo_robot.characters import (
        Character,
        CreativityProfile,
        GeneralProfile,
        PhaseProfile,
        SocialProfile,
        find_character,
        list_characters,
        load_character,
        load_character_text,
    )
    from yolo_robot.characters.serialize import (
        character_data,
        character_to_toml,
        every,
        same_character,
    )
    from yolo_robot.color import Brightness, Color, LightState
    from yolo_robot.errors import (
        BehaviorError,
        CharacterError,
        ConfigError,
        HardwareError,
        ScenarioError,
        YoloError,
    )
    from yolo_robot.events import Event, EventType
    from yolo_robot.hooks import HOOK_EVENTS, HookEvent, Hooks
    from yolo_robot.launch import (
        Interaction,
        SessionSpec,
        Simulation,
        build_session,
        interact,
        simulate,
    )
    from yolo_robot.scenario import Scenario, find_scenario, load_scenario
    from yolo_robot.session import Session
    from yolo_robot.vocab import Direction, Phase, RecognitionMode, Role, Shape, Technique

__all__ = [
    "HOOK_EVENTS",
    "LIGHT_KINDS",
    "MOVEMENTS",
    "NOTHING",
    "Behavior",
    "BehaviorError",
    "Blink",
    "Brightness",
    "Character",
    "CharacterError",
    "Color",
    "Composed",
    "ConfigError",
    "CreativityProfile",
    "Direction",
    "Event",
    "EventType",
    "GeneralProfile",
    "HardwareError",
    "HookEvent",
    "Hooks",
    "Interaction",
    "LightState",
    "Motion",
    "Move",
    "Output",
    "Phase",
    "PhaseProfile",
    "RecognitionMode",
    "Role",
    "Scenario",
    "ScenarioError",
    "Session",
    "SessionSpec",
    "Shape",
    "Simulation",
    "SocialProfile",
    "StartContext",
    "Technique",
    "YoloError",
    "__version__",
    "build_session",
    "character_data",
    "character_to_toml",
    "every",
    "find_character",
    "find_scenario",
    "interact",
    "list_characters",
    "load_character",
    "load_character_text",
    "load_scenario",
    "register_light_kind",
    "register_movement",
    "same_character",
    "simulate",
]

#: Where each public name lives; imported from there on first use.
_MODULES: dict[str, tuple[str, ...]] = {
    "yolo_robot.behaviors": (
        "LIGHT_KINDS",
        "MOVEMENTS",
        "NOTHING",
        "Behavior",
        "Blink",
        "Composed",
        "Motion",
        "Move",
        "Output",
        "StartContext",
        "register_light_kind",
        "register_movement",
    ),
    "yolo_robot.characters": (
        "Character",
        "CreativityProfile",
        "GeneralProfile",
        "PhaseProfile",
        "SocialProfile",
        "find_character",
        "list_characters",
        "load_character",
        "load_character_text",
    ),
    "yolo_robot.characters.serialize": (
        "character_data",
        "character_to_toml",
        "every",
        "same_character",
    ),
    "yolo_robot.color": (
        "Brightness",
        "Color",
        "LightState",
    ),
    "yolo_robot.errors": (
        "BehaviorError",
        "CharacterError",
        "ConfigError",
        "HardwareError",
        "ScenarioError",
        "YoloError",
    ),
    "yolo_robot.hooks": (
        "HOOK_EVENTS",
        "HookEvent",
        "Hooks",
    ),
    "yolo_robot.launch": (
        "Interaction",
        "Simulation",
        "interact",
        "simulate",
        "SessionSpec",
        "build_session",
    ),
    "yolo_robot.scenario": (
        "Scenario",
        "find_scenario",
        "load_scenario",
    ),
    "yolo_robot.session": ("Session",),
    "yolo_robot.vocab": (
        "Direction",
        "Phase",
        "RecognitionMode",
        "Role",
        "Shape",
        "Technique",
    ),
    "yolo_robot.events": (
        "Event",
        "EventType",
    ),
}
_LAZY = {name: module for module, names in _MODULES.items() for name in names}


def __getattr__(name: str) -> Any:
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'yolo_robot' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # the next lookup is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
