"""The modern API: one way to build a character in Python, equal to the files; new
behaviour kinds that the files, the planner and the simulator pick up; runnable examples."""

from __future__ import annotations

import runpy
from pathlib import Path
from typing import Any

import pytest

import yolo_robot
from yolo_robot import (
    LIGHT_KINDS,
    MOVEMENTS,
    Blink,
    Character,
    CreativityProfile,
    GeneralProfile,
    Move,
    PhaseProfile,
    SocialProfile,
    Technique,
    character_data,
    character_to_toml,
    every,
    find_character,
    list_characters,
    load_character_text,
    same_character,
    simulate,
)

MODERN = Path(__file__).resolve().parents[2] / "examples" / "modern"


def test_public_names_are_explicit_and_importable() -> None:
    assert len(set(yolo_robot.__all__)) == len(yolo_robot.__all__)
    for name in yolo_robot.__all__:
        assert hasattr(yolo_robot, name), name
    namespace: dict[str, Any] = {}
    exec("from yolo_robot import *", namespace)
    assert {k for k in namespace if not k.startswith("__")} | {"__version__"} == set(
        yolo_robot.__all__
    )


def test_python_built_mickey_equals_the_toml_file() -> None:
    namespace = runpy.run_path(str(MODERN / "mickey.py"), run_name="built")
    built: Character = namespace["mickey"]
    shipped = find_character("mickey")
    assert character_data(built) == character_data(shipped)
    assert same_character(built, shipped)


def test_a_difference_is_seen() -> None:
    shipped = find_character("mickey")
    changed = Character(
        "Mickey",
        general=GeneralProfile(
            hello=Blink("ease_in", "red", "high", 3, 2.5),  # 2.5 s instead of 2.0
            goodbye=shipped.general.goodbye,
            puppeteer=shipped.general.puppeteer,
            idle=shipped.general.idle,
        ),
        social=shipped.social,
        creativity=shipped.creativity,
    )
    assert not same_character(changed, shipped)


@pytest.mark.parametrize("name", list_characters())
def test_every_shipped_character_round_trips_through_python(name: str) -> None:
    shipped = find_character(name)
    text = character_to_toml(shipped)
    again = load_character_text(text, f"{name}-again.toml")
    assert same_character(again, shipped)
    assert again.name == shipped.name


def test_building_reads_like_the_file() -> None:
    answer = Move("circle", 50, "forward", 2, 2.0) + Blink("instant", "orange", "high", 2, 2.0)
    ch = Character(
        "Carrot",
        general=GeneralProfile(hello=Blink("ease_in_out", "green", "low", 2, 3.0)),
        social=SocialProfile(
            attention=Blink("instant", "grey", "high", 4, 2.0), attention_delay=10
        ),
        creativity=CreativityProfile(
            rising_action=PhaseProfile(1.0, Technique.MIRROR, every(answer)),
        ),
    )
    from_file = load_character_text(
        """
name = "Carrot"
[general.hello]
blink = { kind = "ease_in_out", color = "green", brightness = "low", repetitions = 2, seconds = 3 }
[social]
attention_delay = 10
[social.attention]
blink = { kind = "instant", color = "grey", brightness = "high", repetitions = 4, seconds = 2.0 }
[creativity.rising_action]
minutes = 1.0
[creativity.rising_action.responses.every]
blink = { kind = "instant", color = "orange", brightness = "high", repetitions = 2, seconds = 2.0 }
move = { shape = "circle", speed = 50, repetitions = 2, seconds = 2.0 }
"""
    )
    assert same_character(ch, from_file)
    ran = simulate(ch, "football", seed=5)
    assert ran.result.reason == "story_end"


def test_a_new_movement_and_light_kind_reach_files_planner_and_simulator(
    behavior_registries: None,
) -> None:
    namespace = runpy.run_path(str(MODERN / "new_movement.py"), run_name="imported")
    assert "triangle" in MOVEMENTS and "strobe" in LIGHT_KINDS
    spinner: Character = namespace["spinner"]
    ran = simulate(spinner, "football", seed=1)
    starts = [r for r in ran.session.log.records if r["type"] == "behavior_start"]
    hello = next(r for r in starts if r["role"] == "hello")
    assert hello["parts"][0]["blink"] == "strobe"
    answers = [r for r in starts if r["role"] == "creativity"]
    assert answers and all(r["parts"][1]["move"] == "triangle" for r in answers)
    # the simulator drove it: the robot went round and came back near its start
    t0 = answers[0]["t"]
    ends = [r for r in ran.session.log.records if r["type"] == "behavior_end"]
    t1 = next(r["t"] for r in ends if r["id"] == answers[0]["id"])
    trail = [(x, y) for t, x, y in ran.world.trail if t0 <= t <= t1]
    span = max(abs(x - trail[0][0]) + abs(y - trail[0][1]) for x, y in trail)
    gap = abs(trail[-1][0] - trail[0][0]) + abs(trail[-1][1] - trail[0][1])
    assert span > 0.1 and gap < 0.05 * span
    # and a file naming it now loads
    ch = load_character_text(
        '[general.idle]\nmove = { shape = "triangle", speed = 40 }\n'.replace(
            "[general.idle]", 'name = "T"\n[general.idle]'
        )
    )
    assert ch.general.idle.parts[0].shape == "triangle"  # type: ignore[attr-defined]


@pytest.mark.parametrize("script", sorted(p.name for p in MODERN.glob("*.py")))
def test_modern_examples_run(
    script: str, capsys: pytest.CaptureFixture[str], behavior_registries: None
) -> None:
    runpy.run_path(str(MODERN / script), run_name="__main__")
    out = capsys.readouterr().out
    assert "story_end" in out or "touches" in out


def test_a_list_is_a_composed_behaviour_wherever_a_behaviour_goes() -> None:
    from yolo_robot import Blink, Character, GeneralProfile, Move, SocialProfile
    from yolo_robot.characters.model import CreativityProfile, PhaseProfile
    from yolo_robot.characters.serialize import every
    from yolo_robot.errors import BehaviorError
    from yolo_robot.vocab import Shape

    blink = Blink("instant", "red", "high", 1, 1.0)
    move = Move("circle", 40, "forward", 1, 2.0)
    listed = Character(
        "listed",
        GeneralProfile(hello=[blink, move]),
        SocialProfile(behaviors=[[blink, move]]),
        CreativityProfile(rising_action=PhaseProfile(responses=every([blink, move]))),
    )
    added = Character(
        "listed",
        GeneralProfile(hello=blink + move),
        SocialProfile(behaviors=(blink + move,)),
        CreativityProfile(rising_action=PhaseProfile(responses=every(blink + move))),
    )
    for ch in (listed, added):
        assert ch.general.hello.parts == (blink, move)
        assert ch.social.behaviors[0].total_duration == 2.0
        assert ch.creativity.rising_action.responses[Shape.LOOPS].parts == (blink, move)
    with pytest.raises(BehaviorError, match=r"general\.hello: expected a behaviour"):
        GeneralProfile(hello="blink red")  # type: ignore[arg-type]
