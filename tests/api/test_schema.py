"""Each behaviour kind's fields are declared once; files, Python, logs, writer and docs
agree because they all come from that declaration (behaviors.schema)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from yolo_robot.behaviors import Blink, Composed, Move
from yolo_robot.behaviors.base import STILL, Output, SimpleBehavior, StartContext
from yolo_robot.behaviors.schema import (
    BEHAVIOR_KINDS,
    BehaviorKind,
    Param,
    kind_of,
    register_behavior_kind,
)
from yolo_robot.characters import find_character, list_characters, load_character_text
from yolo_robot.characters.model import Character, PhaseProfile, SocialProfile
from yolo_robot.characters.serialize import behavior_data, character_to_toml, same_character
from yolo_robot.checks import integer, number
from yolo_robot.color import Color, LightState
from yolo_robot.errors import BehaviorError, CharacterError
from yolo_robot.research.replay import behavior_from_parts

DOCS = Path(__file__).parents[2] / "docs" / "files.md"


def _file_error(toml: str) -> str:
    with pytest.raises(CharacterError) as info:
        load_character_text(toml, "x.toml")
    return str(info.value)


@pytest.mark.parametrize(
    ("build", "toml", "key", "message"),
    [
        (
            lambda: PhaseProfile(minutes=-3),
            'name = "x"\n[creativity.climax]\nminutes = -3\n',
            "creativity.climax.minutes",
            "minutes: must be a number from 0 to 120, got -3",
        ),
        (
            lambda: SocialProfile(attention_delay=-1),
            'name = "x"\n[social]\nattention_delay = -1\n',
            "social.attention_delay",
            "attention_delay: must be a number > 0 and ≤ 86400, got -1",
        ),
        (
            lambda: Blink("instant", "red", seconds=-1),
            'name = "x"\n[general.hello]\nblink = { kind = "instant", color = "red", '
            "seconds = -1 }\n",
            "general.hello.blink.seconds",
            "seconds: must be a number > 0 and ≤ 7200, got -1",
        ),
        (
            lambda: Move("circle", speed=10**400),
            'name = "x"\n[general.hello]\nmove = { shape = "circle", speed = ' + "9" * 400 + " }\n",
            "general.hello.move.speed",
            "speed: must be a number from 0 to 1000, got a 40",
        ),
        (
            lambda: Blink("flash", "red"),
            'name = "x"\n[general.hello]\nblink = { kind = "flash", color = "red" }\n',
            "general.hello.blink.kind",
            "kind: 'flash' is not one of instant, linear, ease_in",
        ),
    ],
)
def test_python_and_files_refuse_the_same_values_with_the_same_message(
    build: object, toml: str, key: str, message: str
) -> None:
    with pytest.raises((CharacterError, BehaviorError)) as info:
        build()  # type: ignore[operator]
    assert message in str(info.value)
    _, _, what = message.partition(": ")
    assert f"x.toml: {key}: {what}" in _file_error(toml)


def _tricky(ch: Character) -> Character:
    """The character with a name and description a hand-written TOML writer gets wrong."""
    from dataclasses import replace

    return replace(
        ch,
        name=f'{ch.name} "the \\ one"',
        description='Line one,\nline "two" — Zoë’s 🚀\ttab\n[general]\nname = "forged"',
    )


@pytest.mark.parametrize("name", list_characters())
def test_every_shipped_character_round_trips_python_toml_python(name: str) -> None:
    original = _tricky(find_character(name))
    text = character_to_toml(original)
    again = load_character_text(text, f"{name}.toml")
    assert same_character(again, original)
    assert (again.name, again.description) == (original.name, original.description)
    # and the names of the behaviours, which same_character leaves aside
    assert again.general.hello.name == original.general.hello.name
    assert [b.name for b in again.social.behaviors] == [b.name for b in original.social.behaviors]
    assert character_to_toml(again) == text  # writing is stable


def test_a_python_character_with_named_parts_round_trips() -> None:
    hello = Composed(
        [Blink("linear", (0.2, 0.4, 0.6), 77.5, 2, 1.5, "blue", name="glow"), Move("rect", 95)],
        name="greeting",
    )
    from yolo_robot.characters.model import GeneralProfile

    ch = Character("Maker", general=GeneralProfile(hello=hello, minimum_touch_seconds=0.5))
    again = load_character_text(character_to_toml(ch))
    assert same_character(again, ch)
    assert again.general.hello.name == "greeting"
    blink, move = again.general.hello.parts
    assert blink.name == "glow" and isinstance(move, Move)
    assert move.requested_speed == 95 and move.speed == 90  # the file keeps what was asked


def test_describe_and_the_log_reader_come_from_the_declaration() -> None:
    parts = [
        Blink("ease_in", "orange", "low", 3, 0.5, "white"),
        Move("spikes", 120, "alternating", 2, 1.5),
    ]
    logged = [p.describe() for p in parts]
    assert logged[0] == {
        "name": "blink.ease_in(orange)",
        "blink": "ease_in",
        "color": "#ff6600",
        "brightness": 120.0,
        "repetitions": 3,
        "seconds": 0.5,
        "end_color": "#ffffff",
    }
    assert logged[1] == {
        "name": "move.spikes",
        "move": "spikes",
        "speed": 90.0,
        "direction": "alternating",
        "repetitions": 2,
        "seconds": 1.5,
    }
    back = behavior_from_parts(logged)
    assert [kind_of(p) for p in back.parts] == [BEHAVIOR_KINDS["blink"], BEHAVIOR_KINDS["move"]]
    assert behavior_data(back)[0] == behavior_data(parts[0])[0]
    assert back.total_duration == 3.0  # the movement counts, as it did when it ran


def test_the_docs_tables_are_the_declaration() -> None:
    doc = DOCS.read_text(encoding="utf-8")
    for kind in BEHAVIOR_KINDS.values():
        assert kind.markdown() in doc, f"docs/files.md: the [{kind.table}] table is stale"


class Pulse(SimpleBehavior):
    """A plugin's behaviour kind: the lights pulse to a level."""

    def __init__(
        self,
        level: float = 100.0,
        repetitions: int = 1,
        seconds: float = 1.0,
        *,
        name: str | None = None,
    ) -> None:
        v = PULSE.check({"level": level, "repetitions": repetitions, "seconds": seconds})
        self.level: float = v["level"]
        super().__init__(v["repetitions"], v["seconds"], name)

    def sample(self, t: float, ctx: StartContext) -> Output:
        return Output(LightState(Color(1, 1, 1), self.level if not self.is_over(t) else 0.0), STILL)

    def describe(self) -> dict[str, object]:
        return PULSE.describe(self)


PULSE = BehaviorKind(
    "pulse",
    Pulse,
    (
        Param("level", number(0, 255), 100.0, doc="brightness of a pulse", type="number"),
        Param("repetitions", integer(0, 10), 1, type="whole number"),
        Param("seconds", number(0, 60, low_open=True), 1.0, type="number"),
    ),
    order=5,
)


@pytest.fixture
def pulse_kind() -> Iterator[BehaviorKind]:
    saved = dict(BEHAVIOR_KINDS)
    register_behavior_kind(PULSE)
    yield PULSE
    BEHAVIOR_KINDS.clear()
    BEHAVIOR_KINDS.update(saved)


def test_a_plugin_kind_is_valid_in_files_logs_writer_and_docs(pulse_kind: BehaviorKind) -> None:
    ch = load_character_text(
        'name = "P"\n[general.hello]\npulse = { level = 200, seconds = 2 }\n'
        'blink = { kind = "instant", color = "red" }\n'
    )
    blink, pulse = ch.general.hello.parts
    assert isinstance(pulse, Pulse) and pulse.level == 200 and isinstance(blink, Blink)
    assert "general.hello.pulse.level: must be a number from 0 to 255, got 300" in _file_error(
        'name = "x"\n[general.hello]\npulse = { level = 300 }\n'
    )
    logged = pulse.describe()
    assert logged == {"name": "pulse", "level": 200.0, "repetitions": 1, "seconds": 2.0}
    assert isinstance(behavior_from_parts([logged]).parts[0], Pulse)
    assert same_character(load_character_text(character_to_toml(ch)), ch)
    assert "| `level` | number | `100.0` |" in pulse_kind.markdown()
    with pytest.raises(BehaviorError, match="exists already"):
        register_behavior_kind(BehaviorKind("pulse", Pulse, PULSE.params))
