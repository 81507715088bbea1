"""The table of slots is the one declaration of a character: the profile classes, the
loader, the writer, the panel's catalogue, the original's names and docs/files.md agree
with it, and the recognition mode is one enum with one error type."""

from __future__ import annotations

import dataclasses
import inspect
import re
from pathlib import Path

import pytest

from yolo_robot import compat
from yolo_robot.behaviors import Blink
from yolo_robot.characters import model
from yolo_robot.characters.loader import load_character_text
from yolo_robot.characters.model import (
    Character,
    GeneralProfile,
    PhaseProfile,
    SocialProfile,
    behavior_catalogue,
)
from yolo_robot.characters.serialize import character_to_toml
from yolo_robot.characters.slots import GROUPS, SLOTS, phase_table, tables, values_markdown
from yolo_robot.errors import BehaviorError, CharacterError
from yolo_robot.planner import Planner
from yolo_robot.vocab import Phase, Profile, RecognitionMode, Shape

from ..conftest import play, touches

DOCS = Path(__file__).resolve().parents[2] / "docs" / "files.md"

#: A file whose behaviours have no names of their own: each takes its place's.
UNNAMED = """\
name = "Places"

[general.hello]
blink = { kind = "instant", color = "red" }

[[social.behaviours]]
blink = { kind = "instant", color = "blue" }

[[social.behaviours]]
move = { shape = "circle" }

[creativity.climax.responses.every]
blink = { kind = "linear", color = "green" }

[creativity.climax.responses.loops]
move = { shape = "loops" }
"""


def test_the_docs_table_of_keys_is_the_table() -> None:
    assert values_markdown() in DOCS.read_text(encoding="utf-8"), "docs/files.md is stale"


@pytest.mark.parametrize(
    ("table", "cls"),
    [
        (Profile.GENERAL, model.GeneralProfile),
        (Profile.SOCIAL, model.SocialProfile),
        (Profile.CREATIVITY, model.CreativityProfile),
        (phase_table(Phase.CLIMAX), model.PhaseProfile),
        ("", model.Character),
    ],
)
def test_each_table_is_its_classs_fields(table: str, cls: type) -> None:
    """A slot's attribute (its last key, or the field_name where the file's spelling is
    not the code's) is a field: no field without a slot (a profile's own ``name``, the
    phases as tables and where a character came from aside)."""
    keys = {s.attribute for s in SLOTS if s.table == table}
    keys |= {t.rpartition(".")[2] for t in tables(table)}
    fields = {f.name for f in dataclasses.fields(cls)}
    own = {"name"} if table in tuple(Profile) else {"source"} if not table else set()
    assert fields - own == keys


def test_a_key_no_slot_declares_is_refused_with_the_tables_keys() -> None:
    text = 'name = "x"\n[general]\nhullo = 1\n[creativity.climax]\nminute = 3\n'
    with pytest.raises(CharacterError) as info:
        load_character_text(text, "x.toml")
    assert info.value.problems == [
        "general.hullo: unknown key (allowed: hello, goodbye, puppeteer, idle, "
        "minimum_touch_seconds, recognition, name)",
        "creativity.climax.minute: unknown key (allowed: minutes, technique, responses)",
    ]


def test_a_behaviour_without_a_name_takes_its_places_and_the_writer_leaves_it_out() -> None:
    ch = load_character_text(UNNAMED, "places.toml")
    named = {path: b.name for path, b in ch.behaviors()}
    assert named["general.hello"] == "hello"
    assert [named[f"social.behaviours[{i}]"] for i in (0, 1)] == ["social[0]", "social[1]"]
    climax = "creativity.climax.responses"
    assert named[f"{climax}.loops"] == "creativity.climax.loops"
    assert named[f"{climax}.spikes"] == "creativity.climax.every"
    text = character_to_toml(ch)
    # only ``every`` is written out shape by shape, so its name is kept
    written = re.findall(r'^name = "(.*)"$', text, flags=re.MULTILINE)
    assert written == ["Places", *["creativity.climax.every"] * (len(Shape.drawable()) - 1)]
    again = load_character_text(text, "again.toml")
    assert {p: b.name for p, b in again.behaviors()} == named


def test_a_profiles_own_name_is_read_and_defaults_to_its_table() -> None:
    ch = load_character_text('name = "x"\n[social]\nname = "Chatty"\n', "x.toml")
    assert (ch.general.name, ch.social.name, ch.creativity.name) == (
        "general",
        "Chatty",
        "creativity",
    )


def test_the_catalogue_names_each_playable_behaviour_by_its_slot() -> None:
    ch = load_character_text(UNNAMED, "places.toml")
    catalogue = behavior_catalogue(ch)
    every = ch.creativity.climax.responses[Shape.SPIKES]
    assert list(catalogue) == [
        "hello",
        "social.0",
        "social.1",
        *(f"climax.{s.value}" for s in Shape.drawable()),
    ]
    assert catalogue["climax.spikes"] is every
    assert catalogue["climax.loops"] is not every


def test_the_originals_names_are_the_compat_profiles_parameters() -> None:
    """The designer's tooltips name the original's attributes: the ones a script passes
    to ``compat``'s profiles (the slots marked ``(new)`` have none)."""
    classes = {
        Profile.GENERAL: compat.GeneralProfile,
        Profile.SOCIAL: compat.SocialProfile,
        Profile.CREATIVITY: compat.CreativityProfile,
    }
    named = 0
    for s in SLOTS:
        if not s.table or s.term.endswith("(new)"):
            continue
        cls = classes[Profile(s.path.split(".")[0])]
        assert s.term in inspect.signature(cls).parameters, s.path
        named += 1
    assert named == 17
    for group in GROUPS[1:]:  # the form's groups name the original's classes
        assert group.term.split()[0] == classes[Profile(group.table)].__name__
    doc = (DOCS.parent / "original-scripts.md").read_text(encoding="utf-8")
    for cls in classes.values():  # the signatures docs/original-scripts.md shows
        shown = ", ".join(inspect.signature(cls).parameters)
        assert f"| `{cls.__name__}`" in doc and f"`({shown})`" in doc, cls.__name__
    defaults = inspect.signature(compat.GeneralProfile).parameters
    assert defaults["minimumTouchTimeInSeconds"].default == GeneralProfile().minimum_touch_seconds
    delay = inspect.signature(compat.SocialProfile).parameters
    assert delay["attentionCallBehaviorDelayInSeconds"].default == 30.0


# -- the recognition mode: one enum, one error type -----------------------------------------
def test_the_recognition_mode_is_the_enum_from_a_file_and_in_python() -> None:
    loaded = load_character_text('name = "x"\n[general]\nrecognition = "Windows"\n', "x.toml")
    assert loaded.general.recognition is RecognitionMode.WINDOWS
    assert GeneralProfile(recognition="gesture").recognition is RecognitionMode.GESTURE  # type: ignore[arg-type]
    assert 'recognition = "windows"' in character_to_toml(loaded)
    assert "recognition" not in character_to_toml(Character("y"))


def test_a_bad_recognition_mode_is_a_character_error_in_python_as_in_a_file() -> None:
    with pytest.raises(CharacterError) as info:
        GeneralProfile(recognition="guess")  # type: ignore[arg-type]
    assert not isinstance(info.value, BehaviorError)
    assert info.value.problems == ["recognition: 'guess' is not one of gesture, windows"]
    with pytest.raises(CharacterError) as filed:
        load_character_text('name = "x"\n[general]\nrecognition = "guess"\n', "x.toml")
    assert filed.value.problems == ["general.recognition: 'guess' is not one of gesture, windows"]


def test_the_planner_and_the_log_header_take_the_mode_from_the_character_or_the_option() -> None:
    windows = Character("w", GeneralProfile(recognition=RecognitionMode.WINDOWS))
    assert Planner(windows).recognition is RecognitionMode.WINDOWS
    assert Planner(windows, recognition=RecognitionMode.GESTURE).recognition == "gesture"
    ch = Character(
        "w",
        GeneralProfile(recognition=RecognitionMode.WINDOWS),
        SocialProfile(behaviors=(Blink("instant", "red"),)),
        model.CreativityProfile(rising_action=PhaseProfile(minutes=1.0)),
    )
    header = play(ch, touches((1.0, 2.5))).events[0]
    assert header["type"] == "session_start" and header["recognition"] == "windows"


def test_the_recognition_option_overrides_the_characters_and_refuses_other_words(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yolo_robot.apps.cli import main
    from yolo_robot.log import read_log

    argv = ["simulate", "-q", "-c", "exuberant", "--seed", "5", "--scenario", "taps"]
    for mode in ("windows", None):
        log = tmp_path / f"{mode}.jsonl"
        extra = ["--recognition", mode] if mode else []
        assert main([*argv, "--log", str(log), *extra]) == 0
        header = next(iter(read_log(log)))
        assert header["recognition"] == (mode or "gesture")  # exuberant's is the default
    with pytest.raises(SystemExit) as refused:
        main([*argv, "--recognition", "window"])
    assert refused.value.code == 1  # a value no option takes, as for --rate
    assert "--recognition: invalid choice: 'window' (choose from" in capsys.readouterr().err


def test_a_null_in_a_draft_is_a_wrong_value_not_an_absent_key() -> None:
    from yolo_robot.characters import character_from_mapping

    draft = {"name": "x", "general": {"hello": None}, "social": {"behaviours": None}}
    with pytest.raises(CharacterError) as info:
        character_from_mapping(draft, "draft")
    hello, listed = info.value.problems
    assert hello.startswith("general.hello: expected a behaviour table (with blink and/or move)")
    assert listed.startswith("social.behaviours: expected an array of behaviour tables, got")


def test_no_module_but_vocab_spells_the_windows_mode() -> None:
    """The mode has one declaration: ``"windows"`` (unlike ``"gesture"``, also a shape
    model's and a window's name) is spelled nowhere else in the package."""
    import ast

    src = Path(model.__file__).resolve().parents[1]
    spelled = [
        path.relative_to(src).as_posix()
        for path in sorted(src.rglob("*.py"))
        for node in ast.walk(ast.parse(path.read_text("utf-8")))
        if isinstance(node, ast.Constant) and node.value == RecognitionMode.WINDOWS.value
    ]
    assert spelled == ["vocab.py"]
