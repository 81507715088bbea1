"""Characters in Python: small helpers beside the profile classes, and the bridge to files.

The one way to build a character in Python is the data classes themselves — a
`Character` of a `GeneralProfile`, a
`SocialProfile` and a `CreativityProfile` of three `PhaseProfile`,
with behaviours made of `Blink` and
`Move` joined with ``+``. This module adds what a file has
and Python lacked: ``every(behaviour)`` (the files' ``responses.every``), a canonical
plain-data view to compare characters however they were made (`character_data`,
`same_character`), and `character_to_toml` to save a Python-built character
as a file that loads back to the same character.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from yolo_robot.behaviors import Behavior
from yolo_robot.behaviors.schema import BEHAVIOR_KINDS, kind_of
from yolo_robot.characters.model import Character, as_behavior
from yolo_robot.characters.slots import SLOTS, behavior_name, to_file
from yolo_robot.vocab import Shape

__all__ = [
    "behavior_data",
    "character_data",
    "character_data_for_file",
    "character_to_toml",
    "every",
    "same_character",
]


def every(behavior: Behavior | Sequence[Behavior]) -> dict[Shape, Behavior]:
    """The same response for every drawable shape (the files' ``responses.every``).

    Args:
        behavior: the response: a behaviour, or a list of them run together.
    """
    return dict.fromkeys(Shape.drawable(), as_behavior(behavior, "every"))


def _part(b: Behavior) -> dict[str, Any]:
    kind = kind_of(b)
    if kind is not None:
        data = kind.to_file(b)
        data.pop("name", None)
        return {"part": kind.table, **data}
    described = dict(b.describe())
    described.pop("name", None)
    return {"part": "other", "other": type(b).__qualname__, **described}


def behavior_data(b: Behavior) -> list[dict[str, Any]]:
    """What a behaviour does, as plain data: its parts, lights first, without names.

    Names and the way parts were grouped do not change what the robot does, nor does the
    order of a light relative to a movement (they drive different outputs), so two
    behaviours with equal data behave the same.

    Args:
        b: any behaviour.
    """
    parts = [_part(p) for p in b.parts]
    order = list(BEHAVIOR_KINDS)
    return sorted(parts, key=lambda p: order.index(p["part"]) if p["part"] in order else -1)


def character_data(ch: Character) -> dict[str, Any]:
    """A character as plain data, for comparing characters however they were built: its
    profiles' slots (not its name or description), every value, the behaviours as data.

    Args:
        ch: the character (loaded from a file or built in Python).
    """
    order = list(Shape)
    doc: dict[str, Any] = {}
    for slot in SLOTS:
        if not slot.table:
            continue
        value = ch.at(slot.path)
        if slot.kind == "value":
            data: Any = to_file(value)
        elif slot.kind == "behaviour":
            data = behavior_data(value)
        elif slot.kind == "behaviours":
            data = [behavior_data(b) for b in value if not b.is_empty]
        else:
            ordered = sorted(value.items(), key=lambda sb: order.index(sb[0]))
            data = {s.value: behavior_data(b) for s, b in ordered}
        _put(doc, slot.path, data)
    return doc


def _put(doc: dict[str, Any], path: str, value: Any) -> None:
    """``doc["a"]["b"] = value`` for the path ``a.b``, making the tables on the way."""
    *tables, key = path.split(".")
    for table in tables:
        doc = doc.setdefault(table, {})
    doc[key] = value


def same_character(a: Character, b: Character) -> bool:
    """True when two characters make the robot do the same things (names aside).

    Args:
        a: one character.
        b: the other.
    """
    return character_data(a) == character_data(b)


# -- writing TOML ----------------------------------------------------------------------------
def _behavior_table(b: Behavior, default_name: str) -> dict[str, Any]:
    """A behaviour as its table in a character file: the parts by kind, the name if set."""
    by_kind: dict[str, list[dict[str, Any]]] = {}
    for p in b.parts:
        kind = kind_of(p)
        if kind is None:
            raise ValueError(f"{type(p).__name__} cannot be written to a character file")
        by_kind.setdefault(kind.table, []).append(kind.to_file(p))
    table: dict[str, Any] = {k: v[0] if len(v) == 1 else v for k, v in by_kind.items()}
    derived = "+".join(p.name for p in b.parts) or "nothing"
    composition = len(b.parts) > 1 or b.parts[0] is not b
    if composition and b.name not in (default_name, derived):
        table["name"] = b.name
    return table


def character_data_for_file(ch: Character) -> dict[str, Any]:
    """The character as the data of a character file (what `character_to_toml` writes):
    each slot that holds something (a value that may be left out, only when it is not
    its default), a behaviour with its name only when it is not the one its place gives.

    Args:
        ch: the character (loaded from a file or built in Python).
    """
    doc: dict[str, Any] = {}
    for slot in SLOTS:
        value = ch.at(slot.path)
        if slot.kind == "value":
            written = to_file(value)
            if slot.write_default or written != slot.default:
                _put(doc, slot.path, written)
        elif slot.kind == "behaviour":
            if not value.is_empty:
                _put(doc, slot.path, _behavior_table(value, behavior_name(slot.path)))
        elif slot.kind == "behaviours":
            listed = [
                _behavior_table(b, behavior_name(f"{slot.path}[{i}]"))
                for i, b in enumerate(value)
                if not b.is_empty
            ]
            if listed:
                _put(doc, slot.path, listed)
        elif value:
            responses = {
                s.value: _behavior_table(b, behavior_name(f"{slot.path}.{s.value}"))
                for s, b in value.items()
            }
            _put(doc, slot.path, responses)
    return doc


def character_to_toml(ch: Character) -> str:
    """The character as a character file's text (written by ``tomli-w``, so any name or
    description — newlines, quotes, non-ASCII — is escaped as TOML needs); loading it gives
    the same character.

    Args:
        ch: the character (loaded from a file or built in Python).
    """
    import tomli_w

    return tomli_w.dumps(character_data_for_file(ch))
