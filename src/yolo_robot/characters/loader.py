"""Character files (TOML) → ``Character``, with every problem reported by its key path.

The loader walks the whole file and collects all problems before raising one
``CharacterError``, so a character author fixes a file in one pass and nothing half-valid
ever runs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

from yolo_robot.behaviors import LIGHT_KINDS, MOVEMENTS, NOTHING, Behavior, Blink, Composed, Move
from yolo_robot.characters.model import (
    Character,
    CreativityProfile,
    GeneralProfile,
    PhaseProfile,
    SocialProfile,
)
from yolo_robot.checks import (
    Invalid,
    Problems,
    escape,
    integer,
    join,
    name_key,
    number,
    one_of,
    parse_toml,
    read_text,
    show,
    text,
)
from yolo_robot.color import Color, parse_brightness
from yolo_robot.errors import CharacterError
from yolo_robot.vocab import Direction, Phase, Shape, Technique

__all__ = [
    "character_from_mapping",
    "find_character",
    "list_characters",
    "load_character",
    "load_character_text",
    "load_characters_text",
]

T = TypeVar("T")

EVERY = "every"


_Problems = Problems
_join = join


def _check_keys(
    table: Mapping[str, Any], allowed: tuple[str, ...], path: str, pr: Problems
) -> None:
    pr.check_keys(table, allowed, path)


def _get(
    table: Mapping[str, Any],
    key: str,
    path: str,
    pr: Problems,
    parse: Callable[[Any], T],
    default: T,
) -> T:
    return pr.get(table, key, path, parse, default)


def _number(
    low: float, high: float = math.inf, *, strict_low: bool = False
) -> Callable[[Any], float]:
    return number(low, high, low_open=strict_low)


_whole = integer(0, 1_000_000, what="a whole number (0 = repeat forever)")
_text = text(10_000)


def _one_of(choices: Mapping[str, Any] | tuple[str, ...]) -> Callable[[Any], str]:
    return one_of(choices)


_BLINK_KEYS = ("kind", "color", "brightness", "repetitions", "seconds", "end_color", "name")
_MOVE_KEYS = ("shape", "speed", "direction", "repetitions", "seconds", "name")


def _tables(value: Any, path: str, pr: _Problems) -> Iterator[tuple[str, Mapping[str, Any]]]:
    if isinstance(value, Mapping):
        yield path, value
    elif isinstance(value, list):
        for i, item in enumerate(value):
            p = _join(path, i)
            if isinstance(item, Mapping):
                yield p, item
            else:
                pr.add(p, f"expected a table, got {show(item)}")
    else:
        pr.add(path, f"expected a table or an array of tables, got {show(value)}")


def _require(table: Mapping[str, Any], keys: tuple[str, ...], path: str, pr: _Problems) -> bool:
    missing = [k for k in keys if k not in table]
    for k in missing:
        pr.add(_join(path, k), "missing (required)")
    return not missing


def _blink(table: Mapping[str, Any], path: str, pr: _Problems) -> Behavior | None:
    before = len(pr.items)
    _check_keys(table, _BLINK_KEYS, path, pr)
    _require(table, ("kind", "color"), path, pr)
    kind = _get(table, "kind", path, pr, _one_of(LIGHT_KINDS), "instant")
    color = _get(table, "color", path, pr, Color.parse, Color(1, 1, 1))
    brightness = _get(table, "brightness", path, pr, parse_brightness, 255.0)
    reps = _get(table, "repetitions", path, pr, _whole, 1)
    seconds = _get(table, "seconds", path, pr, _number(0, 86400, strict_low=True), 1.0)
    end = _get(table, "end_color", path, pr, Color.parse, Color(0, 0, 0))
    name = _get(table, "name", path, pr, _text, "") or None
    if len(pr.items) > before:
        return None
    return Blink(kind, color, brightness, reps, seconds, end, name=name)


def _move(table: Mapping[str, Any], path: str, pr: _Problems) -> Behavior | None:
    before = len(pr.items)
    _check_keys(table, _MOVE_KEYS, path, pr)
    _require(table, ("shape",), path, pr)
    shape = _get(table, "shape", path, pr, _one_of(MOVEMENTS), "straight")
    speed = _get(table, "speed", path, pr, _number(0, 1000), 50.0)
    direction = _get(table, "direction", path, pr, Direction.parse, Direction.FORWARD)
    reps = _get(table, "repetitions", path, pr, _whole, 1)
    seconds = _get(table, "seconds", path, pr, _number(0, 86400, strict_low=True), 1.0)
    name = _get(table, "name", path, pr, _text, "") or None
    if len(pr.items) > before:
        return None
    return Move(shape, speed, direction, reps, seconds, name=name)


def _behavior(value: Any, path: str, pr: _Problems, default_name: str) -> Behavior:
    """A behaviour table: ``blink`` and/or ``move`` (each a table or array), or empty."""
    if not isinstance(value, Mapping):
        pr.add(path, f"expected a behaviour table (with blink and/or move), got {show(value)}")
        return NOTHING
    _check_keys(value, ("blink", "move", "name"), path, pr)
    parts: list[Behavior] = []
    for key, build in (("blink", _blink), ("move", _move)):
        if key in value:
            for p, table in _tables(value[key], _join(path, key), pr):
                b = build(table, p, pr)
                if b is not None:
                    parts.append(b)
    name = _get(value, "name", path, pr, _text, "") or default_name
    return Composed(parts, name=name) if parts else Composed(name=name)


def _general(t: Mapping[str, Any], pr: _Problems) -> GeneralProfile:
    path = "general"
    slots = ("hello", "goodbye", "puppeteer", "idle")
    _check_keys(t, (*slots, "minimum_touch_seconds", "name"), path, pr)
    behaviours = {s: _behavior(t[s], _join(path, s), pr, s) if s in t else NOTHING for s in slots}
    return GeneralProfile(
        minimum_touch_seconds=_get(t, "minimum_touch_seconds", path, pr, _number(0, 3600), 1.0),
        name=_get(t, "name", path, pr, _text, "general"),
        **behaviours,
    )


def _social(t: Mapping[str, Any], pr: _Problems) -> SocialProfile:
    path = "social"
    _check_keys(t, ("attention", "attention_delay", "behaviours", "name"), path, pr)
    attention = (
        _behavior(t["attention"], "social.attention", pr, "attention")
        if "attention" in t
        else NOTHING
    )
    listed: list[Behavior] = []
    if "behaviours" in t:
        items = t["behaviours"]
        if not isinstance(items, list):
            pr.add("social.behaviours", f"expected an array of behaviour tables, got {show(items)}")
        else:
            for i, item in enumerate(items):
                listed.append(_behavior(item, f"social.behaviours[{i}]", pr, f"social[{i}]"))
    return SocialProfile(
        attention=attention,
        attention_delay=_get(
            t, "attention_delay", path, pr, _number(0, 86400, strict_low=True), 30.0
        ),
        behaviours=tuple(b for b in listed if not b.is_empty),
        name=_get(t, "name", path, pr, _text, "social"),
    )


def _phase(t: Any, phase: Phase, pr: _Problems) -> PhaseProfile:
    path = f"creativity.{phase.value}"
    if not isinstance(t, Mapping):
        pr.add(path, f"expected a table, got {show(t)}")
        return PhaseProfile()
    _check_keys(t, ("minutes", "technique", "responses"), path, pr)
    minutes = _get(t, "minutes", path, pr, _number(0, 24 * 60), 5.0)
    technique = _get(t, "technique", path, pr, Technique.parse, Technique.MIRROR)
    responses: dict[Shape, Behavior] = {}
    raw = t.get("responses", {})
    rpath = f"{path}.responses"
    if not isinstance(raw, Mapping):
        pr.add(rpath, f"expected a table of shape = behaviour, got {show(raw)}")
        raw = {}
    if EVERY in raw:
        every = _behavior(raw[EVERY], _join(rpath, EVERY), pr, f"creativity.{phase.value}.every")
        responses = dict.fromkeys(Shape.drawable(), every)
    for key, value in raw.items():
        if key == EVERY:
            continue
        try:
            shape = Shape.parse(key)
            if shape is Shape.NONE:
                raise ValueError("'none' cannot have a response")
        except ValueError:
            pr.add(
                _join(rpath, key),
                f"{show(key)} is not one of "
                f"{', '.join(s.value for s in Shape.drawable())}, {EVERY}",
            )
            continue
        responses[shape] = _behavior(
            value, _join(rpath, key), pr, f"creativity.{phase.value}.{shape.value}"
        )
    responses = {s: b for s, b in responses.items() if not b.is_empty}
    return PhaseProfile(minutes=minutes, technique=technique, responses=responses)


def _creativity(t: Mapping[str, Any], pr: _Problems) -> CreativityProfile:
    _check_keys(t, (*(p.value for p in Phase.story()), "name"), "creativity", pr)
    phases = {
        p.value: _phase(t[p.value], p, pr) if p.value in t else PhaseProfile()
        for p in Phase.story()
    }
    return CreativityProfile(name=_get(t, "name", "creativity", pr, _text, "creativity"), **phases)


def character_from_mapping(data: Mapping[str, Any], source: str = "<character>") -> Character:
    """Build and validate a character from parsed TOML; raise listing every problem."""
    from yolo_robot.plugins import load_plugins

    load_plugins()  # behaviour kinds from installed packages are valid in every file
    pr = _Problems()
    sections = ("general", "social", "creativity")
    _check_keys(data, ("name", "description", *sections), "", pr)
    name = _get(data, "name", "", pr, _text, "")
    if "name" not in data:
        pr.add("name", "missing (required)")
    elif not name.strip():
        pr.add("name", "must not be empty")
    tables: dict[str, Mapping[str, Any]] = {}
    for s in sections:
        value = data.get(s, {})
        if not isinstance(value, Mapping):
            pr.add(s, f"expected a table, got {show(value)}")
            value = {}
        tables[s] = value
    general = _general(tables["general"], pr)
    social = _social(tables["social"], pr)
    creativity = _creativity(tables["creativity"], pr)
    description = _get(data, "description", "", pr, _text, "")
    pr.raise_for(CharacterError, source)
    character = Character(
        name=name,
        general=general,
        social=social,
        creativity=creativity,
        description=description,
        source=source,
    )
    unplayable = character.problems()
    if unplayable:
        raise CharacterError(source, unplayable)
    return character


def load_character_text(text: str, source: str = "<character>") -> Character:
    """A character from TOML text (an upload, a test), validated."""
    try:
        data = parse_toml(text)
    except Invalid as exc:
        raise CharacterError(source, [str(exc)]) from None
    return character_from_mapping(data, source)


#: The former name (it loads one character); kept for scripts written against it.
load_characters_text = load_character_text


def load_character(path: str | Path, *, label: str | None = None) -> Character:
    """A character from a TOML file, validated; errors name the file (its name, or
    ``label``: ``yolo-robot check`` names the path as the user typed it)."""
    p = Path(path)
    name = p.name if label is None else label
    try:
        content = read_text(p)
    except Invalid as exc:
        raise CharacterError(name, [str(exc)]) from None
    return load_character_text(content, name)


def _shipped() -> dict[str, resources.abc.Traversable]:
    folder = resources.files("yolo_robot.characters") / "data"
    return {f.name[:-5]: f for f in folder.iterdir() if f.name.endswith(".toml")}


def list_characters() -> list[str]:
    """Names of the characters shipped with the package (their file stems)."""
    return sorted(_shipped())


def find_character(name_or_path: str | Path) -> Character:
    """A shipped character by name (``mickey``), or a character file by path."""
    shipped = _shipped()
    key = name_key(str(name_or_path)).replace("_", "-")
    if key in shipped:
        f = shipped[key]
        return load_character_text(f.read_text(encoding="utf-8"), f.name)
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return load_character(p)
    raise CharacterError(
        escape(str(name_or_path)),
        [f"no such character: use one of {', '.join(sorted(shipped))} or a .toml file"],
    )
