"""yolo-robot: the mind, simulator and drivers of YOLO, a creativity-stimulating toy robot.

Everything a character author needs is importable from here::

    from yolo_robot import Blink, Character, GeneralProfile, Move, simulate

    hello = Blink("ease_in", "red", "high", 3, 2.0)
    mickey = Character("Mickey", general=GeneralProfile(hello=hello))
    ran = simulate(mickey, "football")

Behaviours are built without any robot, composed with ``+``, and put into the three
profiles of a :class:`Character` — the same thing a TOML character file says
(:func:`load_character`, :func:`character_to_toml`). :func:`interact` runs a character on
the body the environment selects (the robot or the simulator); :class:`Hooks` run your
code on session events. Scripts written for the original YOLO software use
:mod:`yolo_robot.compat` instead.
"""

from __future__ import annotations

__version__ = "0.5.0"

# The imports follow __version__: the session module reads it while the package loads.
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
    load_characters_text,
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
from yolo_robot.hooks import HOOK_EVENTS, HookEvent, Hooks
from yolo_robot.launch import Interaction, Simulation, interact, simulate
from yolo_robot.scenario import Scenario, find_scenario, load_scenario
from yolo_robot.session import Session
from yolo_robot.vocab import Direction, Phase, Role, Shape, Technique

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
    "Role",
    "Scenario",
    "ScenarioError",
    "Session",
    "Shape",
    "Simulation",
    "SocialProfile",
    "StartContext",
    "Technique",
    "YoloError",
    "__version__",
    "character_data",
    "character_to_toml",
    "every",
    "find_character",
    "find_scenario",
    "interact",
    "list_characters",
    "load_character",
    "load_character_text",
    "load_characters_text",
    "load_scenario",
    "register_light_kind",
    "register_movement",
    "same_character",
    "simulate",
]
