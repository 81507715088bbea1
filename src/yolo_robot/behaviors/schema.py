"""Each behaviour kind's fields, declared once: name, type, default, range and doc.

A `BehaviorKind` is the one description of a simple behaviour's parameters. From it
come the checks a behaviour makes when it is built (from Python or a file: the same
message), reading it from a character file (``characters.loader``), what ``describe()``
puts in the log, reading it back from a log (``research.replay``), writing it to a
character file (``characters.serialize``) and the tables in docs/files.md. ``Blink`` and
``Move`` declare theirs beside their classes; a plugin declares a new kind the same way and
registers it with `register_behavior_kind`, and is then valid everywhere.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from yolo_robot.checks import MAX_STORY_SECONDS, Problems, integer, number, show, text
from yolo_robot.errors import BehaviorError

if TYPE_CHECKING:
    from yolo_robot.behaviors.base import Behavior

__all__ = [
    "BEHAVIOR_KINDS",
    "REQUIRED",
    "BehaviorKind",
    "Param",
    "kind_of",
    "register_behavior_kind",
]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: The default of a parameter a file must give.
REQUIRED: Any = _Required()


def _same(value: Any) -> Any:
    return value


@dataclass(frozen=True)
class Param:
    """One parameter of a behaviour kind.

    ``parse`` takes any value (a file's, a log's, a Python caller's) and returns the typed
    value or raises ``Invalid``/``ValueError`` with the message users see. ``attr`` is the
    attribute holding it on the object (default: ``name``); ``to_file`` and ``to_log`` turn
    the typed value into what a character file and the log hold; ``log_attr`` and
    ``log_key`` say where the log's value comes from and goes, when they differ.

    Args:
        name: the key in files, the keyword of the class and (by default) its attribute.
        parse: the typed parser (`yolo_robot.checks`).
        default: the value when a file leaves it out; `REQUIRED` if it may not.
        doc: what it means, for the reference (docs/files.md).
        type: its type in words, for the reference.
        range: the values it takes, for the reference.
        attr: the attribute holding it, if not ``name``.
        to_file: the typed value as a character file holds it.
        to_log: the typed value as the log holds it.
        log_key: its key in the log, if not ``name``.
        log_attr: the attribute the log's value is read from, if not ``attr``.
        label: the field's name in plain words, for a person (the character designer's label).
        hint: what to enter, in plain words (the designer's hint); ``doc`` and ``range`` stay the
            reference's, which names code terms a parent need not read.
        words: a choice's plain words (the designer's option label; the value stays the file's).
    """

    name: str
    parse: Callable[[Any], Any]
    default: Any = REQUIRED
    doc: str = ""
    type: str = ""
    range: str = ""
    attr: str = ""
    to_file: Callable[[Any], Any] = _same
    to_log: Callable[[Any], Any] = _same
    log_key: str = ""
    log_attr: str = ""
    label: str = ""
    hint: str = ""
    words: Callable[[str], str] | None = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def get(self, obj: Any) -> Any:
        """The parameter's value on ``obj``.

        Args:
            obj: a behaviour of this kind.
        """
        return getattr(obj, self.attr or self.name)


_NAME = text(200)


@dataclass(frozen=True)
class BehaviorKind:
    """A simple behaviour kind: its table in files, its class and its parameters.

    Args:
        table: the kind's table in files (``blink``, ``move``), also its key in the log.
        cls: the class (a ``Behavior`` taking the parameters and ``name=`` as keywords).
        params: its parameters, in the order of the class's arguments.
        doc: what the kind does, for the reference.
        order: where its parts go in a composition read from a file (blinks 0, moves 1, plugins
            after), whatever order the modules were imported in.
        label: the kind in plain words (``Light``, ``Move``), for the character designer.
    """

    table: str
    cls: type[Any]
    params: tuple[Param, ...]
    doc: str = ""
    order: int = 100
    label: str = ""
    _by_name: Mapping[str, Param] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_by_name", {p.name: p for p in self.params})

    @property
    def log_key(self) -> str:
        """The key that marks a part of this kind in a log (``blink``, ``move``)."""
        first = self.params[0]
        return first.log_key or first.name

    @property
    def keys(self) -> tuple[str, ...]:
        """The keys of the kind's table in a character file."""
        return (*(p.name for p in self.params), "name")

    # -- building -----------------------------------------------------------------------
    def check(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The constructor's values checked and typed (defaults filled in), or
        ``BehaviorError`` listing each wrong one as ``param: what is wrong``.

        Args:
            values: the constructor's arguments by name.
        """
        pr = Problems()
        out: dict[str, Any] = {}
        for p in self.params:
            if p.name not in values or values[p.name] is REQUIRED:
                if p.required:
                    pr.add(p.name, "missing (required)")
                    continue
                out[p.name] = p.parse(p.default)
            else:
                out[p.name] = pr.value(values[p.name], p.name, p.parse, None)
        if pr:
            raise BehaviorError("; ".join(pr.items))
        return out

    def from_table(self, table: Mapping[str, Any], path: str, pr: Problems) -> Behavior | None:
        """A behaviour from a character file's table; problems go to ``pr`` at ``path``.

        Args:
            table: the kind's table in the file.
            path: where the table is, as a key path.
            pr: the file's problem collector.
        """
        before = len(pr)
        pr.check_keys(table, self.keys, path)
        pr.require(table, [p.name for p in self.params if p.required], path)
        values = {p.name: pr.get(table, p.name, path, p.parse, None) for p in self.params}
        name = pr.get(table, "name", path, _NAME, "") or None
        if len(pr) > before:
            return None
        values = {k: v for k, v in values.items() if k in table}
        try:
            built: Behavior = self.cls(**values, name=name)
        except (BehaviorError, ValueError) as exc:  # a rule across parameters
            pr.add(path, str(exc))
            return None
        return built

    def from_log(self, part: Mapping[str, Any]) -> Behavior:
        """A behaviour from its ``describe()`` record in a log; ``BehaviorError`` if the
        record is not one this version can rebuild.

        Args:
            part: the part's record in the log.
        """
        values: dict[str, Any] = {}
        for p in self.params:
            key = p.log_key or p.name
            if key in part:
                values[p.name] = part[key]
        name = part.get("name")
        built: Behavior = self.cls(**values, name=name if isinstance(name, str) else None)
        return built

    # -- writing ------------------------------------------------------------------------
    def describe(self, obj: Any) -> dict[str, object]:
        """What the log holds for ``obj`` (its ``describe()``).

        Args:
            obj: a behaviour of this kind.
        """
        out: dict[str, object] = {"name": obj.name}
        for p in self.params:
            value = getattr(obj, p.log_attr) if p.log_attr else p.get(obj)
            out[p.log_key or p.name] = p.to_log(value)
        return out

    def to_file(self, obj: Any) -> dict[str, Any]:
        """``obj`` as its table in a character file (its name only if not the default).

        Args:
            obj: a behaviour of this kind.
        """
        out = {p.name: p.to_file(p.get(obj)) for p in self.params}
        default_name = getattr(obj, "default_name", None)
        if callable(default_name) and obj.name != default_name():
            out["name"] = obj.name
        return out

    def markdown(self) -> str:
        """The kind's parameters as the Markdown table in docs/files.md."""
        rows = [
            f"`[{self.table}]` | type | default | range | meaning",
            "---|---|---|---|---",
        ]
        for p in self.params:
            default = "required" if p.required else f"`{_shown_default(p)}`"
            rows.append(f"`{p.name}` | {p.type} | {default} | {p.range} | {p.doc}")
        rows.append("`name` | text | derived | up to 200 characters | shown in logs and the panel")
        return "\n".join(f"| {r} |" for r in rows)


#: The two fields every simple behaviour has (spec §3): declared once for every kind.
REPEAT_PARAMS: tuple[Param, Param] = (
    Param(
        "repetitions",
        integer(0, 1_000_000),
        1,
        doc="how many times (0 = repeat until interrupted)",
        label="How many times",
        type="whole number",
        range="0–1000000",
        hint="how many times; 0: again and again until something else plays",
    ),
    Param(
        "seconds",
        number(0, MAX_STORY_SECONDS, low_open=True),
        1.0,
        doc="the length of one repetition (repetitions × seconds at most 7200: the longest story)",
        label="Seconds each time",
        type="number",
        range=f"> 0 and ≤ {MAX_STORY_SECONDS:g}",
        hint="how long one time lasts, in seconds (more than 0)",
    ),
)


def _shown_default(p: Param) -> str:
    value = p.to_file(p.parse(p.default))
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    return show(value)


#: table name in files ("blink", "move", a plugin's) → its kind. Loader, log reader,
#: writer and docs iterate over this, so a registered kind is valid everywhere.
BEHAVIOR_KINDS: dict[str, BehaviorKind] = {}


def register_behavior_kind(kind: BehaviorKind) -> BehaviorKind:
    """Make a behaviour kind valid in character files, logs, the writer and the docs.

    Args:
        kind: the kind, with its class and parameters.
    """
    if kind.table in BEHAVIOR_KINDS and BEHAVIOR_KINDS[kind.table] is not kind:
        raise BehaviorError(f"behaviour kind {kind.table!r} exists already")
    if kind.table in ("name", "parts"):
        raise BehaviorError(f"{kind.table!r} cannot be a behaviour kind's table")
    BEHAVIOR_KINDS[kind.table] = kind
    ordered = sorted(BEHAVIOR_KINDS.values(), key=lambda k: k.order)  # stable for ties
    BEHAVIOR_KINDS.clear()
    BEHAVIOR_KINDS.update((k.table, k) for k in ordered)
    return kind


def kind_of(behavior: Behavior) -> BehaviorKind | None:
    """The declared kind of a simple behaviour (None for composed and undeclared ones).

    Args:
        behavior: any behaviour.
    """
    for kind in BEHAVIOR_KINDS.values():
        if type(behavior) is kind.cls:
            return kind
    for kind in BEHAVIOR_KINDS.values():  # a subclass (the original API's classes)
        if isinstance(behavior, kind.cls):
            return kind
    return None
