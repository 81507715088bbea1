"""Character files (TOML) → ``Character``, with every problem reported by its key path.

The loader walks the whole file and collects all problems before raising one
``CharacterError``, so a character author fixes a file in one pass and nothing half-valid
ever runs.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from yolo_robot.behaviors import NOTHING, Behavior, Composed
from yolo_robot.behaviors.schema import BEHAVIOR_KINDS
from yolo_robot.characters.model import (
    Character,
    CreativityProfile,
    GeneralProfile,
    PhaseProfile,
    SocialProfile,
    story_problem,
)
from yolo_robot.characters.slots import (
    EVERY,
    NAME,
    PROFILE_NAME,
    Slot,
    behavior_name,
    phase_table,
    table_slots,
    tables,
)
from yolo_robot.checks import (
    Invalid,
    Problems,
    escape,
    join,
    name_key,
    parse_toml,
    path_exists,
    read_text,
    show,
)
from yolo_robot.errors import CharacterError
from yolo_robot.vocab import Phase, Profile, Shape, shape_name_problem

__all__ = [
    "CHARACTERS_DIR_ENV",
    "EVERY",
    "behavior_from_table",
    "character_file_name",
    "character_file_text",
    "character_from_mapping",
    "characters_dir",
    "find_character",
    "list_characters",
    "load_character",
    "load_character_text",
    "own_characters",
]


def _tables(value: Any, path: str, pr: Problems) -> Iterator[tuple[str, Mapping[str, Any]]]:
    if isinstance(value, Mapping):
        yield path, value
    elif isinstance(value, list):
        for i, item in enumerate(value):
            p = join(path, i)
            if isinstance(item, Mapping):
                yield p, item
            else:
                pr.add(p, f"expected a table, got {show(item)}")
    else:
        pr.add(path, f"expected a table or an array of tables, got {show(value)}")


def _behavior(value: Any, path: str, pr: Problems, default_name: str) -> Behavior:
    """A behaviour table: parts of the declared kinds (``blink``, ``move``, a plugin's…),
    each a table or an array of tables, run together; or empty."""
    kinds = BEHAVIOR_KINDS
    if not isinstance(value, Mapping):
        shown = " and/or ".join(kinds)
        pr.add(path, f"expected a behaviour table (with {shown}), got {show(value)}")
        return NOTHING
    pr.check_keys(value, (*kinds, NAME), path)
    parts: list[Behavior] = []
    for key, kind in kinds.items():
        if key in value:
            for p, table in _tables(value[key], join(path, key), pr):
                b = kind.from_table(table, p, pr)
                if b is not None:
                    parts.append(b)
    name = pr.get(value, NAME, path, PROFILE_NAME, "") or default_name
    return Composed(parts, name=name) if parts else Composed(name=name)


def behavior_from_table(value: Any, path: str, name: str | None = None) -> Behavior:
    """One behaviour table (as in a file) checked alone; ``CharacterError`` at ``path``.

    What the designer's "Try it" plays: exactly the behaviour the form shows."""
    pr = Problems()
    built = _behavior(value, path, pr, name or path)
    pr.raise_for(CharacterError, path)
    return built


def _responses(raw: Any, path: str, pr: Problems) -> dict[Shape, Behavior]:
    """A phase's ``responses``: shape = behaviour, and ``every`` for the shapes without."""
    responses: dict[Shape, Behavior] = {}
    if not isinstance(raw, Mapping):
        pr.add(path, f"expected a table of shape = behaviour, got {show(raw)}")
        raw = {}
    if EVERY in raw:
        every = _behavior(raw[EVERY], join(path, EVERY), pr, behavior_name(join(path, EVERY)))
        responses = dict.fromkeys(Shape.drawable(), every)
    for key, value in raw.items():
        if key == EVERY:
            continue
        try:
            shape = Shape.parse(key)
            if shape is Shape.NONE:
                raise ValueError("'none' cannot have a response")
        except ValueError:
            names = [*(s.value for s in Shape.drawable()), EVERY]
            pr.add(join(path, key), shape_name_problem(key, names))
            continue
        name = behavior_name(join(path, shape.value))
        responses[shape] = _behavior(value, join(path, key), pr, name)
    return {s: b for s, b in responses.items() if not b.is_empty}


def _slot(slot: Slot, t: Mapping[str, Any], pr: Problems) -> Any:
    """One slot's value from its table, as the profile classes take it (problems to
    ``pr``; the default when absent or wrong)."""
    if slot.kind == "value":
        assert slot.parse is not None
        if slot.required and slot.key not in t:
            pr.add(slot.path, "missing (required)")
        return pr.get(t, slot.key, slot.table, slot.parse, slot.typed_default)
    given = slot.key in t  # a draft's null is a wrong value, not an absent key
    raw = t.get(slot.key)
    if slot.kind == "behaviour":
        return _behavior(raw, slot.path, pr, behavior_name(slot.path)) if given else NOTHING
    if slot.kind == "responses":
        return _responses(raw, slot.path, pr) if given else {}
    if not given:
        return ()
    if not isinstance(raw, list):
        pr.add(slot.path, f"expected an array of behaviour tables, got {show(raw)}")
        return ()
    listed = [
        _behavior(item, f"{slot.path}[{i}]", pr, behavior_name(f"{slot.path}[{i}]"))
        for i, item in enumerate(raw)
    ]
    return tuple(b for b in listed if not b.is_empty)


def _read(table: str, t: Mapping[str, Any], pr: Problems) -> dict[str, Any]:
    """The values of a table's slots and of its sub-tables' slots, by key path: the keys
    the slots declare (a profile's table also its ``name``), every other key refused."""
    inner = tables(table)
    profile = table in tuple(Profile)
    keys = [
        *(s.key for s in table_slots(table)),
        *(sub.rpartition(".")[2] for sub in inner),
        *([NAME] if profile else []),
    ]
    pr.check_keys(t, keys, table)
    values = {s.path: _slot(s, t, pr) for s in table_slots(table)}
    for sub in inner:
        values.update(_read(sub, pr.table(t.get(sub.rpartition(".")[2], {}), sub), pr))
    if profile:
        values[join(table, NAME)] = pr.get(t, NAME, table, PROFILE_NAME, table)
    return values


def _fields(values: Mapping[str, Any], table: str) -> dict[str, Any]:
    """A table's values by key: the fields of the profile class that holds them."""
    fields = {s.attribute: values[s.path] for s in table_slots(table)}
    if table in tuple(Profile):
        fields[NAME] = values[join(table, NAME)]
    return fields


def character_from_mapping(data: Mapping[str, Any], source: str = "<character>") -> Character:
    """Build and validate a character from parsed TOML; raise listing every problem."""
    from yolo_robot.plugins import load_plugins

    load_plugins()  # behaviour kinds from installed packages are valid in every file
    pr = Problems()
    values = _read("", data, pr)
    phases: dict[str, Any] = {
        p.value: PhaseProfile(**_fields(values, phase_table(p))) for p in Phase.story()
    }
    too_long = story_problem(60.0 * sum(p.minutes for p in phases.values()))
    if too_long is not None:
        pr.add(Profile.CREATIVITY, too_long)
    pr.raise_for(CharacterError, source)
    character = Character(
        **_fields(values, ""),
        general=GeneralProfile(**_fields(values, Profile.GENERAL)),
        social=SocialProfile(**_fields(values, Profile.SOCIAL)),
        creativity=CreativityProfile(**_fields(values, Profile.CREATIVITY), **phases),
        source=source,
    )
    unplayable = character.problems()
    if unplayable:
        raise CharacterError(source, unplayable)
    return character


def load_character_text(text: str, source: str = "<character>") -> Character:
    """A character from TOML text (an upload, a test), validated.

    Args:
        text: the TOML text of a character file.
        source: what the errors name as the file.
    """
    try:
        data = parse_toml(text)
    except Invalid as exc:
        raise CharacterError(source, [str(exc)]) from None
    return character_from_mapping(data, source)


def load_character(path: str | Path, *, label: str | None = None) -> Character:
    """A character from a TOML file, validated; errors name the file (its name, or
    ``label``: ``yolo-robot check`` names the path as the user typed it). A shipped name
    (``"mickey"``: no ``.toml``, no such file) loads that character, as the commands do.

    Args:
        path: the character file, or a shipped character's name.
        label: what the errors name as the file; by default its name.
    """
    p = Path(path)
    name = p.name if label is None else label
    if p.suffix != ".toml" and not p.exists():
        shipped = _shipped()
        key = name_key(str(path)).replace("_", "-")
        if key in shipped:  # a shipped name, as the commands take it (``find_character``)
            return find_character(key)
        raise CharacterError(
            escape(str(path)),
            [
                "no such file, nor a shipped character (find_character names them: "
                f"{', '.join(sorted(shipped))})"
            ],
        )
    try:
        content = read_text(p)
    except Invalid as exc:
        raise CharacterError(name, [str(exc)]) from None
    return load_character_text(content, name)


def _shipped() -> dict[str, resources.abc.Traversable]:
    folder = resources.files("yolo_robot.characters") / "data"
    return {f.name[:-5]: f for f in folder.iterdir() if f.name.endswith(".toml")}


#: The robot's own characters folder (the service sets /var/lib/yolo-robot/characters):
#: its ``NAME.toml`` files are listed and found by name like the shipped ones, and the
#: designer saves into it.
CHARACTERS_DIR_ENV = "YOLO_ROBOT_CHARACTERS_DIR"
#: A file name the folder lists: what `character_file_name` makes.
_OWN_NAME = re.compile(r"[a-z0-9][a-z0-9-]{0,63}")


def characters_dir(env: Mapping[str, str] | None = None) -> Path | None:
    """The characters folder from ``YOLO_ROBOT_CHARACTERS_DIR``, or None when unset."""
    value = (os.environ if env is None else env).get(CHARACTERS_DIR_ENV, "").strip()
    return Path(value) if value else None


def character_file_name(name: str) -> str:
    """The stem a character named ``name`` is saved under (``Red Fox!`` → ``red-fox``)."""
    slug = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")[:64].strip("-")
    return slug or "character"


def own_characters(folder: Path | None = None) -> dict[str, Path]:
    """The folder's character files by name; a shipped name is never shadowed."""
    folder = characters_dir() if folder is None else folder
    if folder is None:
        return {}
    try:
        files = sorted(folder.glob("*.toml"))
    except OSError:
        return {}
    shipped = _shipped()
    return {
        f.stem: f
        for f in files
        if _OWN_NAME.fullmatch(f.stem) and f.stem not in shipped and f.is_file()
    }


def list_characters() -> list[str]:
    """Names of the shipped characters (their file stems) and of the characters folder's."""
    return sorted({*_shipped(), *own_characters()})


def character_file_text(name: str) -> tuple[str, str] | None:
    """The file text of a listed character (shipped, else the folder's) and the file's
    name; None when no character has that name."""
    key = name_key(name).replace("_", "-")
    shipped = _shipped()
    if key in shipped:
        return shipped[key].read_text(encoding="utf-8"), shipped[key].name
    own = own_characters()
    if key in own:
        try:
            return read_text(own[key]), own[key].name
        except Invalid as exc:
            raise CharacterError(own[key].name, [str(exc)]) from None
    return None


def find_character(name_or_path: str | Path) -> Character:
    """A shipped character by name (``mickey``), one of the characters folder's by name,
    or a character file by path.

    Args:
        name_or_path: a character's name, or a character file's path.
    """
    listed = character_file_text(str(name_or_path))
    if listed is not None:
        return load_character_text(*listed)
    p = Path(name_or_path)
    if p.suffix == ".toml" or path_exists(p):
        return load_character(p)
    raise CharacterError(
        escape(str(name_or_path)),
        [f"no such character: use one of {', '.join(list_characters())} or a .toml file"],
    )
