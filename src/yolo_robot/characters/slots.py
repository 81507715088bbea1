"""A character's slots, declared once: key path, kind, default, plain words, original term.

One table says what a character is made of, in a character file's terms. From it come the
designer's form (its fields, order, words and the original's names in tooltips), the JSON
Schema the panel serves (`character_json_schema`, with the behaviour kinds of
``behaviors/schema.py`` and the ranges of the very parsers the loader uses) and the table in
docs/web.md. The tests hold it equal to the profile classes (defaults, parsers), so the
words cannot drift from what the engine reads.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

from yolo_robot.behaviors.schema import BEHAVIOR_KINDS, BehaviorKind, Param
from yolo_robot.characters.loader import EVERY
from yolo_robot.characters.model import (
    ATTENTION_DELAY,
    CHARACTER_NAME,
    CREATIVE_SHARE,
    DEFAULT_CREATIVE_SHARE,
    DESCRIPTION,
    MINIMUM_TOUCH_SECONDS,
    PHASE_MINUTES,
    RECOGNITION,
)
from yolo_robot.checks import schema_of
from yolo_robot.color import NAMED_COLORS, Brightness, Color, parse_brightness
from yolo_robot.vocab import SHAPE_WORDS, Direction, Phase, Shape, Technique

__all__ = [
    "PHASE_WORDS",
    "SLOTS",
    "Slot",
    "character_json_schema",
    "slots",
    "slots_markdown",
]

SlotKind = Literal["value", "behaviour", "behaviours", "responses"]

#: The phases in plain words (the page's words.js says the same for the live panel).
PHASE_WORDS = {
    Phase.RISING_ACTION: "Beginning",
    Phase.CLIMAX: "Climax",
    Phase.FALLING_ACTION: "Ending",
}
#: The original's name of each phase, shown beside the plain word on the shape board.
PHASE_TERMS = {p: p.value.replace("_", " ") for p in Phase.story()}


@dataclass(frozen=True)
class Slot:
    """One part of a character: where it is in a file, what it holds, how people call it."""

    path: str
    kind: SlotKind
    #: Plain words, for a parent or a teacher.
    label: str
    #: The published software's name for it (shown as a tooltip).
    term: str
    help: str = ""
    #: For a value: the parser the loader uses (its range becomes the schema's).
    parse: Callable[[Any], Any] | None = None
    default: Any = None

    def schema(self) -> dict[str, Any]:
        """This slot's JSON Schema (a value's from its parser; behaviours by reference)."""
        if self.kind == "behaviour":
            out: dict[str, Any] = {"$ref": "#/$defs/behaviour"}
        elif self.kind == "behaviours":
            out = {"type": "array", "items": {"$ref": "#/$defs/behaviour"}}
        elif self.kind == "responses":
            keys = [*(s.value for s in Shape.drawable()), EVERY]
            out = {
                "type": "object",
                "properties": {k: {"$ref": "#/$defs/behaviour"} for k in keys},
                "additionalProperties": False,
            }
        else:
            assert self.parse is not None
            out = _value_schema(self.parse)
            out["default"] = self.default
        return {"title": self.label, "description": self.help, "x-term": self.term, **out}


def _phase_slots(p: Phase) -> tuple[Slot, ...]:
    words = PHASE_WORDS[p]
    term = {"rising_action": "rising", "climax": "climax", "falling_action": "falling"}[p.value]
    base = f"creativity.{p.value}"
    return (
        Slot(
            f"{base}.minutes",
            "value",
            f"{words}: how many minutes",
            f"{term}Minutes",
            parse=PHASE_MINUTES,
            default=5.0,
        ),
        Slot(
            f"{base}.technique",
            "value",
            f"{words}: copy the child's shape, or surprise",
            f"{term}Type (StoryArcBehaviorType)",
            help="mirror: answer a shape with that shape's behaviour; contrast: with another "
            "shape's, so a contrast part needs answers for at least two shapes",
            parse=Technique.parse,
            default="mirror",
        ),
        Slot(
            f"{base}.responses",
            "responses",
            f"{words}: what answers each shape",
            f"{term}Dict",
            help="every: the answer to each shape without its own",
        ),
    )


SLOTS: tuple[Slot, ...] = (
    Slot("name", "value", "Name", "Agent name", parse=CHARACTER_NAME, default=""),
    Slot(
        "description",
        "value",
        "What it is like",
        "description",
        parse=DESCRIPTION,
        default="",
    ),
    Slot("general.hello", "behaviour", "Saying hello (the first touch)", "helloBehavior"),
    Slot("general.goodbye", "behaviour", "Saying goodbye (the story is over)", "goodbyeBehavior"),
    Slot(
        "general.puppeteer",
        "behaviour",
        "While the child holds it",
        "pupeteerBehavior",
        help="0 repetitions: as long as it is held",
    ),
    Slot(
        "general.idle",
        "behaviour",
        "Waiting quietly",
        "idleBehavior",
        help="0 repetitions: until something else is due",
    ),
    Slot(
        "general.minimum_touch_seconds",
        "value",
        "Shortest touch that gets an answer (seconds)",
        "minimumTouchTimeInSeconds",
        parse=MINIMUM_TOUCH_SECONDS,
        default=1.0,
    ),
    Slot(
        "general.recognition",
        "value",
        "How it sees the child's shape",
        "recognition (new)",
        help="gesture: the whole touch; windows: the original's 3-second windows",
        parse=RECOGNITION,
        default="gesture",
    ),
    Slot("social.attention", "behaviour", "Calling for attention", "attentionCallBehavior"),
    Slot(
        "social.attention_delay",
        "value",
        "Call for attention after this many seconds without a touch",
        "attentionCallBehaviorDelayInSeconds",
        parse=ATTENTION_DELAY,
        default=30.0,
    ),
    Slot(
        "social.behaviours",
        "behaviours",
        "Friendly answers to a touch",
        "socialBehaviorList",
        help="when there are some, the answers that are not creative are one of these, at random",
    ),
    Slot(
        "creativity.creative_share",
        "value",
        "How often an answer is creative (0 never, 1 always)",
        "creative_share",
        parse=CREATIVE_SHARE,
        default=DEFAULT_CREATIVE_SHARE,
    ),
    *(s for p in Phase.story() for s in _phase_slots(p)),
)


def slots() -> tuple[Slot, ...]:
    """The slots this version of the engine reads."""
    return SLOTS


# -- JSON Schema -------------------------------------------------------------------------------
_COLOR_SCHEMA: dict[str, Any] = {
    "anyOf": [
        {"type": "string", "pattern": "^#[0-9a-fA-F]{6}$"},
        {"type": "string", "enum": sorted(NAMED_COLORS)},
        {
            "type": "array",
            "items": {"type": "number", "minimum": 0, "maximum": 1},
            "minItems": 3,
            "maxItems": 3,
        },
    ],
    "format": "color",
    "x-named": {name: Color.parse(name).hex() for name in sorted(NAMED_COLORS)},
}
_BRIGHTNESS_SCHEMA: dict[str, Any] = {
    "anyOf": [
        {"type": "string", "enum": [b.name.lower() for b in Brightness]},
        {"type": "number", "minimum": 0, "maximum": 255},
    ],
    "x-levels": {b.name.lower(): int(b) for b in Brightness},
}


def _value_schema(parse: Callable[[Any], Any]) -> dict[str, Any]:
    """The schema of what a parser accepts: the checks module's, or a known domain type."""
    noted = schema_of(parse)
    if noted is not None:
        return noted
    if parse == Color.parse:
        return dict(_COLOR_SCHEMA)
    if parse is parse_brightness:
        return dict(_BRIGHTNESS_SCHEMA)
    if parse == Technique.parse:
        return {"type": "string", "enum": [t.value for t in Technique]}
    if parse == Direction.parse:
        return {"type": "string", "enum": [d.value for d in Direction]}
    return {}


def _param_schema(p: Param) -> dict[str, Any]:
    out = _value_schema(p.parse)
    title = p.label or p.name.replace("_", " ").capitalize()
    out.update({"title": title, "description": p.doc, "x-term": p.name, "x-range": p.range})
    # the designer's hint: plain words, never the reference's code terms; a list of choices
    # or a colour picker shows its own range
    shown_range = "" if ("enum" in out or "anyOf" in out) else f"({p.range})"
    out["x-hint"] = p.hint or " ".join(w for w in (p.doc, shown_range) if w)
    if "enum" in out:
        words = p.words or (lambda v: v.replace("_", " "))
        out["x-labels"] = {v: words(v) for v in out["enum"]}
    if not p.required:
        out["default"] = p.to_file(p.parse(p.default))
    return out


def _kind_schema(kind: BehaviorKind) -> dict[str, Any]:
    return {
        "type": "object",
        "title": kind.label or kind.table.capitalize(),
        "description": kind.doc,
        "x-term": kind.table,
        "properties": {
            **{p.name: _param_schema(p) for p in kind.params},
            "name": {"type": "string", "maxLength": 200},
        },
        "required": [p.name for p in kind.params if p.required],
        "additionalProperties": False,
    }


def _nest(flat: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """``{"general.hello": s}`` → nested object schemas, as a character file nests tables."""
    root: dict[str, Any] = {"type": "object", "properties": {}, "additionalProperties": False}
    for path, schema in flat.items():
        node = root
        *parents, leaf = path.split(".")
        for key in parents:
            node = node["properties"].setdefault(
                key, {"type": "object", "properties": {}, "additionalProperties": False}
            )
        node["properties"][leaf] = schema
    return root


def character_json_schema() -> dict[str, Any]:
    """The JSON Schema of a character file's data, generated from `SLOTS` and the
    registered behaviour kinds; ``x-slots`` lists the slots in the form's order."""
    kinds = {table: _kind_schema(kind) for table, kind in BEHAVIOR_KINDS.items()}
    behaviour = {
        "type": "object",
        "properties": {
            **{
                table: {
                    "anyOf": [
                        {"$ref": f"#/$defs/{table}"},
                        {"type": "array", "items": {"$ref": f"#/$defs/{table}"}},
                    ]
                }
                for table in kinds
            },
            "name": {"type": "string", "maxLength": 200},
        },
        "additionalProperties": False,
    }
    live = slots()
    schema = _nest({s.path: s.schema() for s in live})
    schema["required"] = ["name"]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "YOLO character",
        **schema,
        "$defs": {**kinds, "behaviour": behaviour},
        "x-slots": [
            {
                "path": s.path,
                "kind": s.kind,
                "label": s.label,
                "term": s.term,
                "help": s.help,
                "default": s.default,
            }
            for s in live
        ],
        "x-kinds": list(kinds),
        "x-shapes": [s.value for s in Shape.drawable()],
        "x-phases": {p.value: _phase_title(p) for p in Phase.story()},
        "x-words": page_words(),
    }


def page_words() -> dict[str, Any]:
    """The words the designer shows for shapes and colours, from their one declaration
    (``vocab``, ``color``): the page keeps no copy of its own."""
    names: dict[str, str] = {}
    for name in NAMED_COLORS:  # the first name of a colour (grey before gray)
        names.setdefault(Color.parse(name).hex(), name)
    return {
        "shape": {s.value: SHAPE_WORDS[s] for s in Shape},
        "a_shape": {s.value: s.a_word for s in Shape.drawable()},
        "colour": names,
    }


def _phase_title(p: Phase) -> str:
    word, term = PHASE_WORDS[p], PHASE_TERMS[p]
    return word if word.lower() == term else f"{word} ({term})"


def slots_markdown() -> str:
    """The slots as the Markdown table of docs/web.md."""
    rows = ["in the designer | in a file | the original's name", "---|---|---"]
    rows += [f"{s.label} | `{s.path}` | `{s.term}`" for s in slots()]
    return "\n".join(f"| {r} |" for r in rows)
