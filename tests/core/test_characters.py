import json
import re
from pathlib import Path

import pytest

from yolo_robot.behaviors import Behavior, Blink, Move
from yolo_robot.characters import (
    find_character,
    list_characters,
    load_character,
    load_character_text,
)
from yolo_robot.color import WHITE, Color
from yolo_robot.errors import CharacterError
from yolo_robot.vocab import Direction, Phase, Shape, Technique

from ..conftest import character

FIVE = [Shape.CURVED, Shape.LOOPS, Shape.RECT, Shape.SPIKES, Shape.STRAIGHT]


def blink_of(b: Behavior, i: int = 0) -> Blink:
    parts = [p for p in b.parts if isinstance(p, Blink)]
    return parts[i]


def move_of(b: Behavior) -> Move:
    (m,) = [p for p in b.parts if isinstance(p, Move)]
    return m


def spec(x: Blink | Move) -> tuple[object, ...]:
    if isinstance(x, Blink):
        return (x.kind, x.color.rgb, x.brightness, x.repetitions, x.seconds, x.end_color.rgb)
    return (x.shape, x.speed, x.direction, x.repetitions, x.seconds)


def test_the_shipped_characters_are_listed_by_file_stem() -> None:
    assert list_characters() == sorted(
        [
            "exuberant",
            "harmonious",
            "aloof",
            "neutral",
            "hello-world",
            "mickey",
            "barbie",
            "bugs-bunny",
            "genie",
            "sunny",
        ]
    )


@pytest.mark.parametrize(
    ("name", "idle_colour", "creative_colour"),
    [
        ("exuberant", (0.5, 0, 0.5), (0.5, 0, 0.5)),
        ("harmonious", (1.0, 0.55, 0), (1.0, 0.55, 0)),
        ("aloof", (0, 0, 0.5), (0, 1, 0)),
        ("neutral", (1, 1, 1), (1, 1, 1)),
    ],
)
def test_presets_have_the_published_values(
    name: str, idle_colour: tuple, creative_colour: tuple
) -> None:
    ch = find_character(name)
    g = ch.general
    assert g.minimum_touch_seconds == 1.0
    black = (0.0, 0.0, 0.0)
    assert spec(blink_of(g.hello)) == ("ease_in", WHITE.rgb, 180, 3, 2.0, black)
    assert spec(blink_of(g.goodbye)) == ("ease_out", WHITE.rgb, 180, 3, 2.0, black)
    assert spec(blink_of(g.puppeteer)) == ("instant", WHITE.rgb, 255, 0, 1.0, black)
    assert spec(blink_of(g.idle)) == ("ease_in_out", idle_colour, 255, 1, 2.0, black)
    c = ch.creativity
    assert [p.minutes for p in (c.rising_action, c.climax, c.falling_action)] == [2.0, 5.0, 2.0]
    assert [p.technique for p in (c.rising_action, c.climax, c.falling_action)] == [
        Technique.MIRROR,
        Technique.CONTRAST,
        Technique.MIRROR,
    ]
    for shape in FIVE:
        slow = c.rising_action.responses[shape]
        assert spec(move_of(slow)) == (
            shape.value,
            30,
            Direction.FORWARD,
            2,
            1.5 if shape is Shape.STRAIGHT else 3.5,
        )
        assert spec(blink_of(slow)) == ("ease_in_out", creative_colour, 255, 1, 3.0, black)
        fast = c.climax.responses[shape]
        assert spec(move_of(fast)) == (shape.value, 90, Direction.FORWARD, 2, 1.5)
        assert move_of(fast).requested_speed == 95
        assert spec(blink_of(fast)) == ("ease_in_out", creative_colour, 255, 1, 1.0, black)
        assert c.falling_action.responses[shape] is not None
    assert set(c.rising_action.responses) == set(FIVE)


def test_exuberant_social_profile() -> None:
    s = find_character("exuberant").social
    assert s.attention_delay == 30
    assert spec(blink_of(s.attention)) == ("ease_in_out", (1, 0, 0), 255, 1, 3.0, (0, 0, 0))
    assert spec(move_of(s.attention)) == ("spikes", 90, Direction.ALTERNATING, 2, 1.5)
    assert [spec(move_of(b)) for b in s.behaviors[:2]] == [
        ("spikes", 80, Direction.FORWARD, 3, 1.5),
        ("loops", 80, Direction.FORWARD, 3, 1.5),
    ]
    assert spec(blink_of(s.behaviors[2])) == ("instant", (1, 0, 0), 255, 1, 2.5, (0, 0, 0))
    assert all(spec(blink_of(b))[4] == 4.5 for b in s.behaviors[:2])


def test_harmonious_and_aloof_social_profiles() -> None:
    h = find_character("harmonious").social
    c = (1.0, 0.25, 0.0)
    assert spec(blink_of(h.attention)) == ("ease_in", c, 180, 1, 1.0, (0, 0, 0))
    assert spec(move_of(h.attention)) == ("circle", 40, Direction.FORWARD, 3, 5.0)
    assert [spec(move_of(b)) for b in h.behaviors[:2]] == [
        ("curved", 40, Direction.FORWARD, 2, 6.0),
        ("rect", 50, Direction.FORWARD, 2, 6.0),
    ]
    assert spec(blink_of(h.behaviors[2]))[4] == 3.0
    a = find_character("aloof").social
    assert a.attention.is_empty and a.attention_delay == 30
    assert [spec(move_of(b)) for b in a.behaviors[:2]] == [
        ("straight", 20, Direction.FORWARD, 1, 5.0),
        ("straight", 20, Direction.REVERSE, 1, 5.0),
    ]
    assert spec(blink_of(a.behaviors[2])) == ("ease_in_out", (0, 0, 0.1), 120, 1, 8.0, (0, 0, 0))
    n = find_character("neutral").social
    assert n.attention.is_empty and n.behaviors == () and n.attention_delay == 30


def test_hello_world_has_only_a_hello() -> None:
    ch = find_character("hello-world")
    assert spec(blink_of(ch.general.hello)) == ("ease_in_out", (1, 1, 1), 120, 2, 2.0, (1, 1, 1))
    for b in (ch.general.goodbye, ch.general.puppeteer, ch.general.idle, ch.social.attention):
        assert b.is_empty
    assert ch.social.behaviors == ()
    assert ch.creativity.total_seconds == 15 * 60
    assert all(not ch.creativity.phase(p).responses for p in Phase.story())
    assert {ch.creativity.phase(p).technique for p in Phase.story()} == {Technique.MIRROR}


def test_mickey_and_barbie() -> None:
    m = find_character("mickey")
    red = (1.0, 0.0, 0.0)
    assert spec(blink_of(m.general.hello)) == ("ease_in", red, 255, 3, 2.0, (0, 0, 0))
    assert spec(blink_of(m.general.puppeteer)) == ("instant", red, 255, 0, 1.0, (0, 0, 0))
    assert spec(blink_of(m.social.attention)) == ("ease_in_out", red, 255, 3, 3.0, (0, 0, 0))
    assert spec(move_of(m.social.behaviors[0])) == ("circle", 90, Direction.FORWARD, 3, 1.5)
    assert len(m.social.behaviors) == 2
    c = m.creativity
    assert [c.rising_action.minutes, c.climax.minutes, c.falling_action.minutes] == [3.1, 5.1, 3.1]
    assert c.climax.technique is Technique.CONTRAST
    assert set(c.climax.responses) == set(Shape.drawable())
    assert spec(move_of(c.climax.responses[Shape.RECT])) == ("loops", 30, Direction.FORWARD, 2, 1.5)
    b = find_character("barbie")
    assert spec(blink_of(b.social.attention)) == ("ease_out", (1, 0.4, 0.6), 255, 3, 1.0, (0, 0, 0))
    assert {p.technique for p in (b.creativity.rising_action, b.creativity.climax)} == {
        Technique.MIRROR
    }
    assert spec(blink_of(b.creativity.climax.responses[Shape.LOOPS]))[1] == (1, 0.3, 1)


def test_bugs_bunny_and_genie() -> None:
    bb = find_character("bugs-bunny")
    assert bb.social.attention_delay == 10
    assert spec(blink_of(bb.general.idle)) == ("ease_in_out", (0.05,) * 3, 120, 1, 2.0, (1, 0.4, 0))
    assert spec(blink_of(bb.social.attention)) == ("instant", (0.05,) * 3, 255, 4, 2.0, (0, 0, 0))
    assert spec(move_of(bb.creativity.climax.responses[Shape.CURVED])) == (
        "spikes",
        80,
        Direction.FORWARD,
        3,
        2.0,
    )
    assert spec(move_of(bb.creativity.falling_action.responses[Shape.CURVED]))[1] == 30
    g = find_character("genie")
    assert g.social.attention_delay == 15
    assert spec(blink_of(g.social.attention)) == (
        "ease_in_out",
        (0, 0.4, 1),
        255,
        5,
        0.5,
        (1, 0, 0),
    )
    assert [spec(blink_of(g.general.idle, i))[0] for i in (0, 1)] == ["instant", "ease_out"]
    (social,) = g.social.behaviors
    assert spec(move_of(social)) == ("circle", 90, Direction.FORWARD, 5, 3.0)
    assert g.creativity.total_seconds == pytest.approx(3 * 5.1 * 60)


def test_errors_name_the_file_the_key_path_and_what_is_allowed(tmp_path: Path) -> None:
    f = tmp_path / "mickey.toml"
    f.write_text(
        'name = "Mickey"\n'
        "[[social.behaviours]]\n"
        'blink = { kind = "instant", color = "red" }\n'
        "[[social.behaviours]]\n"
        'move = { shape = "loop", speed = 40 }\n'
        "[general]\nminimum_touch_seconds = -1\n"
        "[general.hello]\n"
        'blink = { kind = "flash", color = "reddish", seconds = 0 }\n'
        '[creativity.climax]\ntechnique = "copy"\n'
        "[creativity.climax.responses.triangle]\n"
        'move = { shape = "circle" }\n',
        encoding="utf-8",
    )
    with pytest.raises(CharacterError) as info:
        load_character(f)
    text = str(info.value)
    assert (
        "mickey.toml: social.behaviours[1].move.shape: 'loop' is not one of straight, spikes"
        in text
    )
    assert "mickey.toml: general.minimum_touch_seconds:" in text
    assert "general.hello.blink.kind: 'flash' is not one of instant, linear" in text
    assert "general.hello.blink.color: 'reddish' is not a colour" in text
    assert "general.hello.blink.seconds:" in text
    assert "creativity.climax.technique: 'copy' is not one of mirror, contrast" in text
    assert "creativity.climax.responses.triangle: 'triangle' is not one of" in text
    assert len(info.value.problems) == 7
    assert isinstance(info.value, ValueError)


def test_unknown_keys_missing_keys_and_bad_toml() -> None:
    with pytest.raises(CharacterError) as info:
        character('nam = "x"\n[general.hello]\nblink = { color = "red", colour = "red" }\n')
    problems = info.value.problems
    assert "nam: unknown key (allowed: name, description, general, social, creativity)" in problems
    assert "name: missing (required)" in problems
    assert "general.hello.blink.kind: missing (required)" in problems
    assert any(p.startswith("general.hello.blink.colour: unknown key") for p in problems)
    with pytest.raises(CharacterError, match="not valid TOML"):
        character("name = \n")


def test_colours_as_names_hex_or_rgb() -> None:
    ch = character(
        'name = "c"\n[general.hello]\nblink = [\n'
        ' { kind = "instant", color = "red" },\n'
        ' { kind = "instant", color = "#00ff00" },\n'
        ' { kind = "instant", color = [0, 0, 1] },\n]\n'
    )
    assert [blink_of(ch.general.hello, i).color for i in range(3)] == [
        Color(1, 0, 0),
        Color(0, 1, 0),
        Color(0, 0, 1),
    ]


def test_unknown_character_name_lists_the_choices() -> None:
    with pytest.raises(CharacterError, match="use one of aloof, barbie"):
        find_character("donald")


def test_the_readme_character_example_is_valid() -> None:
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    start = readme.index('```toml\nname = "Firefly"') + len("```toml\n")
    ch = character(readme[start : readme.index("```", start)])
    assert ch.name == "Firefly" and len(ch.social.behaviors) == 1
    assert ch.creativity.total_seconds == (2 + 3 + 5) * 60


@pytest.mark.parametrize(
    ("name", "said"),
    [
        ("evil\u202egnp.exe", "U+202E (right-to-left override)"),
        ("two\nlines", "U+000A (a control character)"),
        ("bell\x07", "U+0007 (a control character)"),
        ("isolate\u2066x", "U+2066 (left-to-right isolate)"),
    ],
)
def test_a_name_is_one_line_of_plain_text(name: str, said: str) -> None:
    """A name the page and the terminal show in a line: an override would turn the rest of
    the page's header around it backwards, a newline would split a log line."""
    escaped = json.dumps(name)  # TOML's basic strings take JSON's escapes
    with pytest.raises(
        CharacterError, match=re.escape(f"name: must be one line of plain text: it holds {said}")
    ):
        load_character_text(f"name = {escaped}", "odd.toml")
    assert load_character_text('name = "Zoë the Fox"', "ok.toml").name == "Zoë the Fox"
