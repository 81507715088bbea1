"""The first five minutes (issue 24): how often a shape gets a shape answer, the rule that
says which shapes can, the default character made for a first play, and errors that speak
the page's words."""

from __future__ import annotations

import dataclasses
import re
from importlib import resources

import pytest

from yolo_robot import DEFAULT_CHARACTER, simulate
from yolo_robot.apps.cli import main
from yolo_robot.behaviors import Blink
from yolo_robot.characters import (
    CreativityProfile,
    find_character,
    list_characters,
    load_character,
    load_character_text,
)
from yolo_robot.characters.serialize import character_to_toml
from yolo_robot.errors import CharacterError
from yolo_robot.scenario import scenario_from_text
from yolo_robot.vocab import A_SHAPE_WORDS, SHAPE_WORDS, Phase, Shape, Technique

MINIMAL = """
name = "Tiny"
[[social.behaviours]]
blink = { kind = "instant", color = "red", seconds = 1.0 }
[creativity]
creative_share = SHARE
[creativity.rising_action]
minutes = 10.0
technique = "mirror"
[creativity.rising_action.responses.every]
blink = { kind = "instant", color = "yellow", seconds = 1.0 }
"""


def _with_share(share: float) -> str:
    return MINIMAL.replace("SHARE", repr(share))


# -- creative_share: a field of the creativity profile -----------------------------------------
def test_creative_share_is_read_written_and_checked() -> None:
    ch = load_character_text(_with_share(0.8))
    assert ch.creativity.creative_share == 0.8
    back = load_character_text(character_to_toml(ch))
    assert back.creativity.creative_share == 0.8
    assert "creative_share = 0.8" in character_to_toml(ch)
    with pytest.raises(CharacterError) as info:
        load_character_text(_with_share(1.5), "tiny.toml")
    assert str(info.value) == (
        "tiny.toml: creativity.creative_share: must be a share from 0 to 1, got 1.5"
    )
    with pytest.raises(CharacterError, match="creative_share: must be"):
        CreativityProfile(creative_share=-0.1)
    assert CreativityProfile().creative_share == 0.5


@pytest.mark.parametrize("name", list_characters())
def test_characters_from_the_published_software_keep_its_50_50(name: str) -> None:
    ch = find_character(name)
    if name == DEFAULT_CHARACTER:
        return
    assert ch.creativity.creative_share == 0.5
    if ch.creativity.total_seconds and any(ch.creativity.phase(p).responses for p in Phase.story()):
        assert "creative_share 0.5" in ch.description


def _answers(share: float, seed: int = 1) -> list[dict[str, object]]:
    ran = simulate(load_character_text(_with_share(share)), "football", seed=seed)
    return [
        r
        for r in ran.session.log.records
        if r["type"] == "behavior_start" and r["role"] in ("social", "creativity")
    ]


def test_the_planner_follows_the_share() -> None:
    always = _answers(1.0)
    never = _answers(0.0)
    # a touch that made no shape can only get a friendly move, whatever the share
    drawn = [r for r in always if r.get("reason") != "no_shape"]
    assert len(drawn) >= 10 and {r["role"] for r in drawn} == {"creativity"}
    assert never and {r["role"] for r in never} == {"social"}
    # the friendly move says why: the share (as the page words it)
    assert {r["reason"] for r in never} == {"chance", "no_shape"}
    assert {r["creative_share"] for r in never} == {0.0}
    mostly = _answers(0.8, seed=5)
    creative = sum(r["role"] == "creativity" for r in mostly)
    assert 0.6 < creative / len(mostly) < 1.0


def test_a_social_answer_by_chance_carries_the_share_and_the_drawn_shape() -> None:
    starts = _answers(0.5, seed=2)
    social = [r for r in starts if r["role"] == "social"]
    assert social, "seed 2 gives some friendly moves at 0.5"
    for r in social:
        assert r["creative_share"] == 0.5
        assert r["reason"] in ("chance", "no_shape")
        assert r["drawn"] in {s.value for s in Shape}
        if r["reason"] == "chance":
            assert r["drawn"] != "none"


# -- the rule: which shapes get a creative answer ----------------------------------------------
def test_a_shape_without_its_own_entry_gets_no_creative_answer_in_any_technique() -> None:
    exuberant = find_character("exuberant")
    assert exuberant.creativity.climax.technique is Technique.CONTRAST
    for phase in Phase.story():
        assert exuberant.creative_answers(phase, Shape.CIRCLE) == ()
        assert exuberant.creative_answers(phase, Shape.FORWARD_AND_BACK) == ()
    mirrored = exuberant.creative_answers(Phase.RISING_ACTION, Shape.SPIKES)
    assert [s for s, _ in mirrored] == [Shape.SPIKES]
    contrasted = exuberant.creative_answers(Phase.CLIMAX, Shape.SPIKES)
    assert [s for s, _ in contrasted] == [Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT]
    assert exuberant.creative_answers(Phase.CLIMAX, Shape.NONE) == ()
    assert exuberant.unanswered() == [
        (Shape.CIRCLE, Phase.story()),
        (Shape.FORWARD_AND_BACK, Phase.story()),
    ]


def test_a_zero_share_leaves_no_creative_answer_while_there_are_friendly_moves() -> None:
    ch = load_character_text(_with_share(0.0))
    assert ch.creative_answers(Phase.RISING_ACTION, Shape.SPIKES) == ()
    alone = dataclasses.replace(ch, social=dataclasses.replace(ch.social, behaviors=()))
    assert len(alone.creative_answers(Phase.RISING_ACTION, Shape.SPIKES)) == 1


def test_check_warns_about_shapes_without_a_creative_answer(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["check", "exuberant"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1:] == [
        "exuberant: warning: a circle (circle) never gets a shape answer, only friendly moves",
        "exuberant: warning: a forward-and-back (forward_and_back) never gets a shape answer, "
        "only friendly moves",
    ]
    assert main(["check", "mickey"]) == 0
    assert "warning" not in capsys.readouterr().out


def test_check_names_the_phases_where_a_shape_gets_only_a_friendly_answer(
    tmp_path: pytest.TempPathFactory, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (
        MINIMAL.replace("SHARE", "0.5")
        + """
[creativity.climax]
minutes = 1.0
technique = "contrast"
[creativity.climax.responses.spikes]
blink = { kind = "instant", color = "blue", seconds = 1.0 }
[creativity.climax.responses.curved]
blink = { kind = "instant", color = "green", seconds = 1.0 }
"""
    )
    path = tmp_path / "arc.toml"  # type: ignore[operator]
    path.write_text(text)
    assert main(["check", str(path)]) == 0
    warnings = [line for line in capsys.readouterr().out.splitlines() if "warning" in line]
    circle = "a circle (circle) only ever gets a friendly answer in the climax and the falling"
    assert f"{path}: warning: {circle} action" in warnings
    assert len(warnings) == len(Shape.drawable())  # spikes and curved: the falling action


@pytest.mark.parametrize("name", list_characters())
def test_every_shipped_character_answers_every_shape_or_says_why_not(name: str) -> None:
    ch = find_character(name)
    for shape, _ in ch.unanswered():
        said = ch.description
        assert shape.word in said or "answers no shape" in said, (name, shape)


# -- the default character, made for a first play ----------------------------------------------
def _luminance(c: object) -> float:
    def lin(v: float) -> float:
        return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4

    r, g, b = (lin(getattr(c, k)) for k in ("red", "green", "blue"))
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def test_the_default_character_is_made_for_a_first_play() -> None:
    ch = find_character(DEFAULT_CHARACTER)
    assert DEFAULT_CHARACTER == "sunny" and ch.name == "Sunny"
    assert ch.unanswered() == []
    techniques = {ch.creativity.phase(p).technique for p in Phase.story()}
    assert techniques == {Technique.MIRROR, Technique.CONTRAST}
    assert ch.creativity.creative_share >= 0.75  # at least 3 of 4 drawn shapes
    lights = [
        part
        for b in (
            ch.general.hello,
            ch.general.goodbye,
            ch.general.idle,
            ch.social.attention,
            *ch.social.behaviors,
            *(b for p in Phase.story() for b in ch.creativity.phase(p).responses.values()),
        )
        for part in b.parts
        if isinstance(part, Blink)
    ]
    assert lights
    for light in lights:
        # no near-black, no dark purple: every colour reads on the dark mat
        assert _luminance(light.color) >= 0.2, (light.name, light.color)
        assert light.brightness >= 100, light.name
    # each shape answers in its own colour (a contrast is seen to be another shape)
    own = {
        shape: next(p.color for p in b.parts if isinstance(p, Blink))
        for shape, b in ch.creativity.rising_action.responses.items()
    }
    assert len(set(own.values())) == len(Shape.drawable())


def test_the_commands_open_the_default_character() -> None:
    from yolo_robot.apps.cli import build_parser

    parser = build_parser()
    for command in (["sim"], ["simulate"]):
        assert parser.parse_args(command).character == DEFAULT_CHARACTER
    from yolo_robot.web.controller import PanelController

    assert PanelController().character.name == "Sunny"


# -- the page's words in file errors -------------------------------------------------------------
def test_a_page_word_is_told_the_file_name_and_a_near_miss_is_suggested() -> None:
    text = MINIMAL.replace("SHARE", "0.5").replace("responses.every]", "responses.zigzag]")
    with pytest.raises(CharacterError) as info:
        load_character_text(text, "t.toml")
    assert (
        "t.toml: creativity.rising_action.responses.zigzag: 'zigzag' is not a shape name: "
        "the zig-zag is spikes"
    ) in str(info.value)
    move = MINIMAL.replace("SHARE", "0.5").replace(
        'blink = { kind = "instant", color = "red", seconds = 1.0 }',
        'move = { shape = "loop", speed = 40, seconds = 1.0 }',
    )
    with pytest.raises(CharacterError) as info:
        load_character_text(move, "t.toml")
    assert re.search(
        r"social\.behaviours\[0\]\.move\.shape: 'loop' is not one of .*; did you mean loops\?",
        str(info.value),
    )
    with pytest.raises(ValueError, match="'wave' is not a shape name: the wave is curved"):
        Shape.parse("wave")


def test_a_scenario_names_the_page_word_too() -> None:
    text = 'name = "x"\n[[actions]]\nat = 1.0\ndo = "drag"\nshape = "rectangle"\nseconds = 2.0\n'
    with pytest.raises(Exception, match="'rectangle' is not a shape name: the rectangle is rect"):
        scenario_from_text(text, "s.toml")


def test_the_page_tables_of_shape_words_are_the_vocabulary() -> None:
    js = (resources.files("yolo_robot.web") / "static" / "words.js").read_text("utf-8")

    def table(name: str) -> dict[str, str]:
        body = re.search(rf"const {name} = \{{(.*?)\}};", js, re.S)
        assert body, name
        return dict(re.findall(r'(\w+): "([^"]*)"', body.group(1)))

    assert table("SHAPE") == {s.value: w for s, w in SHAPE_WORDS.items()}
    assert table("A_SHAPE") == {s.value: w for s, w in A_SHAPE_WORDS.items()}


def test_load_character_takes_a_shipped_name() -> None:
    assert load_character("mickey").name == "Mickey"
    with pytest.raises(CharacterError, match="find_character"):
        load_character("nobody-at-all")


def test_docs_files_give_both_names_of_every_shape() -> None:
    from pathlib import Path

    doc = (Path(__file__).parents[2] / "docs" / "files.md").read_text(encoding="utf-8")
    rows = "\n".join(f"| `{s.value}` | {SHAPE_WORDS[s]} |" for s in Shape.drawable())
    assert "| file name | the page's word |\n|---|---|\n" + rows + "\n" in doc
    assert "creative_share = 0.5" in doc and "`Character.creative_answers`" in doc


def test_simulate_prints_plain_lines_and_every_field_only_when_verbose(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["simulate", "--scenario", "football", "--seed", "3"]
    assert main(argv) == 0
    plain = capsys.readouterr().out.splitlines()
    assert "00:04.000  YOLO says hello" in plain
    assert not any("path" in line or "▶" in line for line in plain)
    assert main([*argv, "--verbose"]) == 0
    verbose = capsys.readouterr().out.splitlines()
    assert "00:04.000  ▶ hello: hello" in verbose
    paths = [line for line in verbose if line.startswith("00:04.000  path source=touch")]
    assert paths and "dt=[220, 20, 20, 20, … 125 values]" in paths[0]  # the log keeps them all
    assert max(len(line) for line in verbose) < 300
    assert len(verbose) > len(plain)
