"""Characters in Python: small helpers beside the profile classes, and the bridge to files.

The one way to build a character in Python is the data classes themselves — a
:class:`~yolo_robot.characters.Character` of a :class:`GeneralProfile`, a
:class:`SocialProfile` and a :class:`CreativityProfile` of three :class:`PhaseProfile`,
with behaviours made of :class:`~yolo_robot.behaviors.Blink` and
:class:`~yolo_robot.behaviors.Move` joined with ``+``. This module adds what a file has
and Python lacked: ``every(behaviour)`` (the files' ``responses.every``), a canonical
plain-data view to compare characters however they were made (:func:`character_data`,
:func:`same_character`), and :func:`character_to_toml` to save a Python-built character
as a file that loads back to the same character.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from yolo_robot.behaviors import Behavior, Blink, Move
from yolo_robot.characters.model import Character, PhaseProfile, as_behavior
from yolo_robot.color import Brightness, Color
from yolo_robot.vocab import Phase, Shape

__all__ = [
    "behavior_data",
    "character_data",
    "character_to_toml",
    "every",
    "same_character",
]


def every(behavior: Behavior | Sequence[Behavior]) -> dict[Shape, Behavior]:
    """The same response for every drawable shape (the files' ``responses.every``)."""
    return dict.fromkeys(Shape.drawable(), as_behavior(behavior, "every"))


def _part(b: Behavior) -> dict[str, Any]:
    if isinstance(b, Blink):
        return {
            "blink": b.kind,
            "color": b.color.rgb,
            "brightness": b.brightness,
            "repetitions": b.repetitions,
            "seconds": b.seconds,
            "end_color": b.end_color.rgb,
        }
    if isinstance(b, Move):
        return {
            "move": b.shape,
            "speed": b.requested_speed,
            "direction": b.direction.value,
            "repetitions": b.repetitions,
            "seconds": b.seconds,
        }
    described = dict(b.describe())
    described.pop("name", None)
    return {"other": type(b).__qualname__, **described}


def behavior_data(b: Behavior) -> list[dict[str, Any]]:
    """What a behaviour does, as plain data: its parts, lights first, without names.

    Names and the way parts were grouped do not change what the robot does, nor does the
    order of a light relative to a movement (they drive different outputs), so two
    behaviours with equal data behave the same.
    """
    parts = [_part(p) for p in b.parts]
    return [p for p in parts if "move" not in p] + [p for p in parts if "move" in p]


def _phase_data(p: PhaseProfile) -> dict[str, Any]:
    order = list(Shape)
    return {
        "minutes": p.minutes,
        "technique": p.technique.value,
        "responses": {
            s.value: behavior_data(b)
            for s, b in sorted(p.responses.items(), key=lambda sb: order.index(sb[0]))
        },
    }


def character_data(ch: Character) -> dict[str, Any]:
    """A character as plain data, for comparing characters however they were built."""
    g, s, c = ch.general, ch.social, ch.creativity
    return {
        "general": {
            "hello": behavior_data(g.hello),
            "goodbye": behavior_data(g.goodbye),
            "puppeteer": behavior_data(g.puppeteer),
            "idle": behavior_data(g.idle),
            "minimum_touch_seconds": g.minimum_touch_seconds,
        },
        "social": {
            "attention": behavior_data(s.attention),
            "attention_delay": s.attention_delay,
            "behaviours": [behavior_data(b) for b in s.behaviours if not b.is_empty],
        },
        "creativity": {p.value: _phase_data(c.phase(p)) for p in Phase.story()},
    }


def same_character(a: Character, b: Character) -> bool:
    """True when two characters make the robot do the same things (names aside)."""
    return character_data(a) == character_data(b)


# -- writing TOML ----------------------------------------------------------------------------
def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"{v!r} cannot be written to a character file")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + " }"
    raise ValueError(f"{v!r} cannot be written to a character file")


def _brightness(level: float) -> str | float:
    for b in Brightness:
        if float(b) == level:
            return b.name.lower()
    return level


def _color(c: tuple[float, float, float]) -> str | list[float]:
    text = str(Color(*c))
    return text if not text.startswith("#") else list(c)


def _behavior_lines(b: Behavior, table: str) -> list[str]:
    blinks: list[dict[str, Any]] = []
    moves: list[dict[str, Any]] = []
    for p in b.parts:
        if isinstance(p, Blink):
            blinks.append(
                {
                    "kind": p.kind,
                    "color": _color(p.color.rgb),
                    "brightness": _brightness(p.brightness),
                    "repetitions": p.repetitions,
                    "seconds": p.seconds,
                    "end_color": _color(p.end_color.rgb),
                }
            )
        elif isinstance(p, Move):
            moves.append(
                {
                    "shape": p.shape,
                    "speed": p.requested_speed,
                    "direction": p.direction.value,
                    "repetitions": p.repetitions,
                    "seconds": p.seconds,
                }
            )
        else:
            raise ValueError(f"{type(p).__name__} cannot be written to a character file")
    lines = [f"[{table}]"]
    for key, items in (("blink", blinks), ("move", moves)):
        if len(items) == 1:
            lines.append(f"{key} = {_value(items[0])}")
        elif items:
            lines.append(f"{key} = [")
            lines.extend(f"  {_value(i)}," for i in items)
            lines.append("]")
    return [*lines, ""]


def character_to_toml(ch: Character) -> str:
    """The character as a character file's text; loading it gives the same character."""
    out = [f"name = {_value(ch.name)}"]
    if ch.description:
        out.append(f"description = {_value(ch.description)}")
    g = ch.general
    out += ["", "[general]", f"minimum_touch_seconds = {_value(g.minimum_touch_seconds)}", ""]
    for slot in ("hello", "goodbye", "puppeteer", "idle"):
        b: Behavior = getattr(g, slot)
        if not b.is_empty:
            out += _behavior_lines(b, f"general.{slot}")
    s = ch.social
    out += ["[social]", f"attention_delay = {_value(s.attention_delay)}", ""]
    if not s.attention.is_empty:
        out += _behavior_lines(s.attention, "social.attention")
    for b in s.behaviours:
        lines = _behavior_lines(b, "")
        out += ["[[social.behaviours]]", *lines[1:]]
    for p in Phase.story():
        ph = ch.creativity.phase(p)
        out += [
            f"[creativity.{p.value}]",
            f"minutes = {_value(ph.minutes)}",
            f"technique = {_value(ph.technique.value)}",
            "",
        ]
        for shape, b in ph.responses.items():
            out += _behavior_lines(b, f"creativity.{p.value}.responses.{shape.value}")
    return "\n".join(out).rstrip() + "\n"
