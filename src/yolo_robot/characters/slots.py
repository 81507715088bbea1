"""A character's slots, declared once: key path, kind, default, plain words, original term.

One table says what a character is made of, in a character file's terms. From it come the
profile classes' defaults and checks (``characters.model``), what the loader reads and what
it refuses (``characters.loader``), what the writer writes (``characters.serialize``), the
panel's list of playable behaviours (`behavior_catalogue`), the designer's form (its
fields, order, words and the original's names in tooltips), the JSON Schema the panel
serves (`character_json_schema`, with the behaviour kinds of ``behaviors/schema.py`` and
the ranges of the very parsers the loader uses) and the tables of docs/web.md and
docs/files.md. A slot's last key is the profile class's field of that name.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import Enum
from functools import cache
from typing import Any, Literal

from yolo_robot.behaviors.schema import BEHAVIOR_KINDS, BehaviorKind, Param
from yolo_robot.checks import MAX_STORY_SECONDS, member, number, schema_of, text
from yolo_robot.color import NAMED_COLORS, Brightness, Color, parse_brightness
from yolo_robot.vocab import (
    SHAPE_WORDS,
    Direction,
    Phase,
    Profile,
    RecognitionMode,
    Role,
    Shape,
    Technique,
)

__all__ = [
    "ATTENTION_DELAY",
    "CHARACTER_NAME",
    "CREATIVE_SHARE",
    "DEFAULT_CREATIVE_SHARE",
    "DESCRIPTION",
    "EVERY",
    "GROUPS",
    "MINIMUM_TOUCH_SECONDS",
    "NAME",
    "PHASE_MINUTES",
    "PHASE_WORDS",
    "PROFILE_NAME",
    "RECOGNITION",
    "SLOTS",
    "Group",
    "Slot",
    "behavior_name",
    "character_json_schema",
    "default",
    "phase_table",
    "played_slots",
    "slot",
    "slots",
    "slots_markdown",
    "table_slots",
    "tables",
    "to_file",
    "values_markdown",
]

SlotKind = Literal["value", "behaviour", "behaviours", "responses"]

#: The slots' own values: the loader reads files with these parsers and the profile
#: classes check them when made, so ``PhaseProfile(minutes=-3)`` in Python is refused with
#: the message a file gets (``minutes: must be a number from 0 to 1440, got -3``).
MINIMUM_TOUCH_SECONDS = number(0, 3600)
ATTENTION_DELAY = number(0, 86400, low_open=True)
PHASE_MINUTES = number(0, MAX_STORY_SECONDS / 60)
#: How often a touch that could get either kind of answer gets a creative one (the rest get
#: a friendly move); 0.5 is the published software's fixed 50/50 choice.
CREATIVE_SHARE = number(0, 1, what="a share")
DEFAULT_CREATIVE_SHARE = 0.5
#: A profile's own ``name`` (every profile table may hold one; its default is the
#: profile's: ``general``, ``social``, ``creativity``).
PROFILE_NAME = text(200, one_line=True)
CHARACTER_NAME = text(200, non_empty=True, one_line=True)
DESCRIPTION = text(10_000)
#: What the answer after a release recognises (``GeneralProfile.recognition``).
RECOGNITION = member(RecognitionMode)
#: The key of ``responses`` that answers each shape without an answer of its own.
EVERY = "every"
#: The key of a profile's (or a behaviour's) own name in its table.
NAME = "name"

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
    #: The published software's name for it (shown as a tooltip): the attribute of the
    #: original's profile classes (``yolo_robot.compat``), or words with ``(new)``.
    term: str
    help: str = ""
    #: For a value: the parser the loader uses (its range becomes the schema's).
    parse: Callable[[Any], Any] | None = None
    #: For a value: the default as a file holds it.
    default: Any = None
    #: For behaviours: why they run, in the log's ``role``.
    role: Role | None = None
    #: A behaviour that may repeat forever (0 repetitions): it is ended by what comes next.
    repeats: bool = False
    #: For a value: written to a file even when it is the default (False: only when it
    #: differs; a new slot so leaves the files written before it as they were).
    write_default: bool = True
    #: For a value: a short word for docs/files.md's type column.
    type: str = ""
    #: For a value: a file must give it.
    required: bool = False
    #: The profile class's field that holds it, where the file's key is spelled otherwise
    #: (files keep ``behaviours``; the code's names spell ``behavior``).
    field_name: str = ""

    @property
    def table(self) -> str:
        """The path of the table that holds it (``""``: the file's top level)."""
        return self.path.rpartition(".")[0]

    @property
    def key(self) -> str:
        """Its key in that table."""
        return self.path.rpartition(".")[2]

    @property
    def attribute(self) -> str:
        """The profile class's field that holds it (its key, unless `field_name` says)."""
        return self.field_name or self.key

    @property
    def typed_default(self) -> Any:
        """The default as the profile classes hold it (``"mirror"`` → ``Technique.MIRROR``);
        a required value's is only a placeholder, kept as it is."""
        assert self.parse is not None, self.path
        return self.default if self.required else self.parse(self.default)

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


def to_file(value: Any) -> Any:
    """A profile's value as a file holds it (an enum by its word)."""
    return value.value if isinstance(value, Enum) else value


def phase_table(p: Phase) -> str:
    """The path of a phase's table (``creativity.climax``)."""
    return f"{Profile.CREATIVITY}.{p.value}"


def _phase_slots(p: Phase) -> tuple[Slot, ...]:
    words = PHASE_WORDS[p]
    first, *rest = p.value.split("_")
    term = first + "".join(w.capitalize() for w in rest)  # the original's risingAction…
    base = phase_table(p)
    return (
        Slot(
            f"{base}.minutes",
            "value",
            f"{words}: how many minutes",
            f"{term}TimeInMinutes",
            parse=PHASE_MINUTES,
            default=5.0,
            type="number",
        ),
        Slot(
            f"{base}.technique",
            "value",
            f"{words}: copy the child's shape, or surprise",
            f"{term}BehaviorType",
            help="mirror: answer a shape with that shape's behaviour; contrast: with another "
            "shape's, so a contrast part needs answers for at least two shapes",
            parse=Technique.parse,
            default="mirror",
            type="text",
        ),
        Slot(
            f"{base}.responses",
            "responses",
            f"{words}: what answers each shape",
            f"{term}BehaviorDict",
            help="every: the answer to each shape without its own",
            role=Role.CREATIVITY,
        ),
    )


SLOTS: tuple[Slot, ...] = (
    Slot(
        "name",
        "value",
        "Name",
        "Agent name",
        parse=CHARACTER_NAME,
        default="",
        type="text",
        required=True,
    ),
    Slot(
        "description",
        "value",
        "What it is like",
        "description (new)",
        parse=DESCRIPTION,
        default="",
        write_default=False,
        type="text",
    ),
    Slot(
        "general.hello",
        "behaviour",
        "Saying hello (the first touch)",
        "helloBehavior",
        role=Role.HELLO,
    ),
    Slot(
        "general.goodbye",
        "behaviour",
        "Saying goodbye (the story is over)",
        "goodbyeBehavior",
        role=Role.GOODBYE,
    ),
    Slot(
        "general.puppeteer",
        "behaviour",
        "While the child holds it",
        "pupeteerBehavior",
        help="0 repetitions: as long as it is held",
        role=Role.PUPPETEER,
        repeats=True,
    ),
    Slot(
        "general.idle",
        "behaviour",
        "Waiting quietly",
        "idleBehavior",
        help="0 repetitions: until something else is due",
        role=Role.IDLE,
        repeats=True,
    ),
    Slot(
        "general.minimum_touch_seconds",
        "value",
        "Shortest touch that gets an answer (seconds)",
        "minimumTouchTimeInSeconds",
        parse=MINIMUM_TOUCH_SECONDS,
        default=1.0,
        type="number",
    ),
    Slot(
        "general.recognition",
        "value",
        "How it sees the child's shape",
        "recognition (new)",
        help="gesture: the whole touch; windows: the original's 3-second windows",
        parse=RECOGNITION,
        default=RecognitionMode.GESTURE.value,
        write_default=False,
        type="text",
    ),
    Slot(
        "social.attention",
        "behaviour",
        "Calling for attention",
        "attentionCallBehavior",
        role=Role.ATTENTION,
    ),
    Slot(
        "social.attention_delay",
        "value",
        "Call for attention after this many seconds without a touch",
        "attentionCallBehaviorDelayInSeconds",
        parse=ATTENTION_DELAY,
        default=30.0,
        type="number",
    ),
    Slot(
        "social.behaviours",
        "behaviours",
        "Friendly answers to a touch",
        "socialBehaviorList",
        help="when there are some, the answers that are not creative are one of these, at random",
        role=Role.SOCIAL,
        field_name="behaviors",
    ),
    Slot(
        "creativity.creative_share",
        "value",
        "How often an answer is creative (0 never, 1 always)",
        "creative_share (new)",
        parse=CREATIVE_SHARE,
        default=DEFAULT_CREATIVE_SHARE,
        type="number",
    ),
    *(s for p in Phase.story() for s in _phase_slots(p)),
)

_BY_PATH = {s.path: s for s in SLOTS}


@dataclass(frozen=True)
class Group:
    """A table of the file as a form groups its slots: the top level, or a profile."""

    table: str
    label: str
    #: The original's class for it (``yolo_robot.compat``), shown as a tooltip.
    term: str = ""


GROUPS: tuple[Group, ...] = (
    Group("", "Who it is"),
    Group(
        Profile.GENERAL,
        "Every story: hello, goodbye, being held, waiting",
        "GeneralProfile",
    ),
    Group(
        Profile.SOCIAL,
        "Being social: answers to a touch, the call for attention",
        "SocialProfile (PersonalityProfile)",
    ),
    Group(
        Profile.CREATIVITY,
        "The story's three parts: answering the child's shapes",
        "CreativityProfile",
    ),
)


def slot(path: str) -> Slot:
    """The slot at a key path (``general.minimum_touch_seconds``)."""
    return _BY_PATH[path]


def default(path: str) -> Any:
    """A value slot's default as the profile classes hold it."""
    return _BY_PATH[path].typed_default


@cache
def table_slots(table: str) -> tuple[Slot, ...]:
    """The slots a table holds itself (not its sub-tables'), in the table's order."""
    return tuple(s for s in SLOTS if s.table == table)


@cache
def tables(table: str = "") -> tuple[str, ...]:
    """The paths of the tables directly inside ``table`` (the top level's: the profiles)."""
    prefix = f"{table}." if table else ""
    found: dict[str, None] = {}
    for s in SLOTS:
        rest = s.path.removeprefix(prefix)
        if s.path.startswith(prefix) and "." in rest:
            found[prefix + rest.split(".")[0]] = None
    return tuple(found)


def behavior_name(path: str) -> str:
    """The name a behaviour without its own ``name`` gets from its place in a file
    (``general.hello`` → ``hello``; ``social.behaviours[2]`` → ``social[2]``;
    ``creativity.climax.responses.loops`` → ``creativity.climax.loops``): what the log
    shows, and what the writer leaves out."""
    table, _, key = path.rpartition(".")
    if table in _BY_PATH and _BY_PATH[table].kind == "responses":
        return f"{_BY_PATH[table].table}.{key}"
    if key.endswith("]") and "[" in key:
        owner, _, index = key.partition("[")
        return f"{_BY_PATH[f'{table}.{owner}'].role}[{index}"
    return key


def played_slots() -> Iterator[Slot]:
    """The slots that hold behaviours, in the table's order."""
    return (s for s in SLOTS if s.kind != "value")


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
    behavior = {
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
    schema["required"] = [s.path for s in live if s.required]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "YOLO character",
        **schema,
        "$defs": {**kinds, "behaviour": behavior},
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
        "x-groups": [{"table": g.table, "label": g.label, "term": g.term} for g in GROUPS],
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


def _range(schema: dict[str, Any]) -> str:
    """A value schema's range in the words of docs/files.md."""
    if "enum" in schema:
        return ", ".join(schema["enum"])
    if schema.get("type") == "string":
        least = ", not empty" if schema.get("minLength") else ""
        return f"up to {schema['maxLength']} characters{least}"
    if "exclusiveMinimum" in schema:
        return f"> {schema['exclusiveMinimum']:g} and ≤ {schema['maximum']:g}"
    return f"{schema['minimum']:g}–{schema['maximum']:g}"


_HOLDS = {
    "behaviour": "a behaviour table",
    "behaviours": "an array of behaviour tables",
    "responses": "shape = behaviour table",
}


def values_markdown() -> str:
    """Every slot as the Markdown table of docs/files.md: key, type, default, range."""
    rows = ["key | type | default | range | meaning", "---|---|---|---|---"]
    for s in SLOTS:
        meaning = f"{s.label}{f' ({s.help})' if s.help else ''}"
        if s.kind != "value":
            rows.append(f"`{s.path}` | {_HOLDS[s.kind]} | nothing | | {meaning}")
            continue
        assert s.parse is not None
        shown = "required" if s.required else f"`{_toml(s.default)}`"
        rows.append(
            f"`{s.path}` | {s.type} | {shown} | {_range(_value_schema(s.parse))} | {meaning}"
        )
    return "\n".join(f"| {r} |" for r in rows)


def _toml(value: Any) -> str:
    return f'"{value}"' if isinstance(value, str) else str(value)
