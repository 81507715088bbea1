"""What happens in a session, as data: the event types of the log and the ``Event`` record.

One list of event types (`EventType`) serves the planner and the session that emit
them, the log that writes them, the hooks that react to them, the web panel that streams
them and the research tools that read logs back. Its values are the log schema's ``type``
strings (docs/log-schema.md), so ``EventType.TOUCH_START == "touch_start"`` and a record
read back from a file compares equal to the enum member.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from yolo_robot import checks
from yolo_robot.vocab import RecognitionMode

if TYPE_CHECKING:
    from yolo_robot.behaviors.base import Behavior

__all__ = [
    "EVENTS",
    "FAULT_TYPES",
    "SCHEMA_VERSION",
    "EndReason",
    "Event",
    "EventSpec",
    "EventType",
    "FieldSpec",
    "Key",
    "Outcome",
    "SocialReason",
    "Trigger",
    "Window",
    "shape_fields",
]

#: The log schema's version (docs/log-schema.md); a header says which one it was written in.
SCHEMA_VERSION = 2


class EventType(StrEnum):
    """The ``type`` of a session-log event (the log schema spells them, so do these)."""

    SESSION_START = "session_start"
    SYNC = "sync"
    TOUCH_START = "touch_start"
    TOUCH_END = "touch_end"
    SHAPE = "shape"
    PHASE = "phase"
    BEHAVIOR_START = "behavior_start"
    BEHAVIOR_END = "behavior_end"
    STORY_END = "story_end"
    SESSION_END = "session_end"
    ERROR = "error"
    #: Raw movement: a touch's sensor counts or a behaviour's wheel commands.
    PATH = "path"
    #: Faults of the robot (docs/log-schema.md): the optical sensor lost (unplugged, or
    #: not found at the start) and back, reports the kernel dropped (SYN_DROPPED), control
    #: ticks late past a threshold (a stall when very late), a light or wheel driver error.
    SENSOR_LOST = "sensor_lost"
    SENSOR_BACK = "sensor_back"
    SENSOR_DROPPED = "sensor_dropped"
    LATE_TICKS = "late_ticks"
    DEVICE_ERROR = "device_error"


#: The event types that are faults of the robot, not of the child's play (the report, ELAN
#: and BORIS show them on a tier of their own).
FAULT_TYPES: frozenset[EventType] = frozenset(
    {
        EventType.SENSOR_LOST,
        EventType.SENSOR_BACK,
        EventType.SENSOR_DROPPED,
        EventType.LATE_TICKS,
        EventType.DEVICE_ERROR,
    }
)


@dataclass(frozen=True, slots=True)
class Event:
    """One thing that happened, at session time ``t``, with its fields (the log schema).

    Args:
        t: session time, in seconds.
        type: its event type.
        fields: its fields, as the log writes them (docs/log-schema.md).
        cause: the event this one reacts to; the log writes its sequence number as ``cause``.
        behavior: for ``behavior_start``: the behaviour itself (for hooks; not logged).
    """

    t: float
    type: EventType
    fields: dict[str, Any] = field(default_factory=dict)
    cause: Event | None = field(default=None, compare=False, repr=False)
    behavior: Behavior | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {"t": round(self.t, 6), "type": str(self.type), **self.fields}


class Trigger(StrEnum):
    """Why a behaviour started (``behavior_start.trigger``)."""

    TOUCH_START = "touch_start"
    FIRST_TOUCH = "first_touch"
    TOUCH_END = "touch_end"
    #: ``windows`` recognition: a creative answer to the shape of the rest at release.
    RELEASE = "release"
    ATTENTION_TIMER = "attention_timer"
    NOTHING_DUE = "nothing_due"
    STORY_END = "story_end"
    MANUAL = "manual"
    SYNC_START = "sync_start"
    SYNC_END = "sync_end"


class EndReason(StrEnum):
    """Why a session ended (``session_end.reason``); an exception's is ``error: <Type>: …``."""

    STORY_END = "story_end"
    TIME_LIMIT = "time_limit"
    STOP = "stop"
    PANEL_STOP = "panel_stop"
    RESTART = "restart"
    SHUTDOWN = "shutdown"
    INTERRUPTED = "interrupted"
    SIGTERM = "sigterm"
    SIGINT = "sigint"
    SIGHUP = "sighup"
    SIGQUIT = "sigquit"
    HUB_STOP = "hub_stop"
    #: A replay in the web panel (not a session's own log) reached its end or was stopped.
    REPLAY_END = "replay_end"
    REPLAY_STOPPED = "replay_stopped"
    #: The prefix of an exception's reason (``error: ValueError: …``).
    ERROR = "error"


class Outcome(StrEnum):
    """How a behaviour ended (``behavior_end.outcome``)."""

    COMPLETED = "completed"
    INTERRUPTED = "interrupted"


class Window(StrEnum):
    """Which part of a touch's path a ``shape`` is of (``shape.window``)."""

    GESTURE = "gesture"
    HELD = "held"
    RELEASE = "release"


class SocialReason(StrEnum):
    """Why a social move answered a touch, not a shape (``behavior_start.reason``)."""

    CHANCE = "chance"
    NO_ANSWER = "no_answer"
    NO_SHAPE = "no_shape"


class Key(StrEnum):
    """Field names that several modules read (spelled here, once)."""

    SHAPE = "shape"
    CONFIDENCE = "confidence"
    WINDOW = "window"
    POINTS = "points"
    WINDOW_START = "window_start"
    WINDOW_END = "window_end"
    PROVISIONAL = "provisional"
    REASON = "reason"
    ROLE = "role"
    PHASE = "phase"
    TECHNIQUE = "technique"
    ANSWERED_WITH = "answered_with"
    INDEX = "index"
    TRIGGER = "trigger"
    OUTCOME = "outcome"


@dataclass(frozen=True, slots=True)
class FieldSpec:
    """One field of an event: its type and unit, whether every event of the type has it,
    and the reader's check (None: not checked on reading).

    Args:
        name: the field's key in the log.
        type: its Python type (``float``, ``str``, ``list``...).
        unit: its unit (``s``, ``ms``), if any.
        required: whether every event of the type has it.
        check: the reader's check (a typed parser of `yolo_robot.checks`); None: not checked.
    """

    name: str
    type: type
    unit: str = ""
    required: bool = False
    check: Callable[[Any], Any] | None = None


@dataclass(frozen=True, slots=True)
class EventSpec:
    """The declaration of one event type: its fields, as docs/log-schema.md lists them.

    Args:
        type: the event type.
        fields: its fields, in the order docs/log-schema.md lists them.
    """

    type: EventType
    fields: tuple[FieldSpec, ...] = ()

    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)


_TIME = checks.session_seconds
_NAME = checks.text(10_000)
_CODE = checks.text(200)
_ID = checks.integer(0, 2**53)
_COUNT = checks.integer(0, 2**53)
_FLASH = checks.number(0, 60, what="a time in seconds")
_DURATION = checks.number(0, checks.MAX_SESSION_SECONDS, what="a duration in seconds")
_FLASHES = checks.list_of(checks.list_of(_TIME, length=2))
#: Where a ``path`` comes from: the optical sensor during a touch, or a behaviour's wheels.
PATH_SOURCES = ("touch", "drive")


def _f(
    name: str,
    kind: type,
    unit: str = "",
    *,
    required: bool = False,
    check: Callable[[Any], Any] | None = None,
) -> FieldSpec:
    return FieldSpec(name, kind, unit, required, check)


#: The device of a fault (``optical``, ``lights``, ``wheels``…), and how many times it hit.
_DEVICE = _f("device", str, required=True, check=_NAME)
_COUNTED = _f("count", int, required=True, check=_COUNT)


def _behavior(*more: FieldSpec) -> tuple[FieldSpec, ...]:
    return (
        _f("name", str, required=True, check=_NAME),
        _f(Key.ROLE, str, "vocab.Role", required=True, check=_NAME),
        _f("id", int, required=True, check=_ID),
        *more,
    )


_SPECS = (
    EventSpec(
        EventType.SESSION_START,
        (
            _f(
                "schema_version",
                int,
                check=checks.integer(1, SCHEMA_VERSION, what="a known schema_version"),
            ),
            _f("session_id", str, check=_CODE),
            _f("started_at", str, "ISO 8601"),
            _f("software", str),
            _f("versions", dict, check=checks.mapping("the versions of the software")),
            _f("os", dict),
            _f("git", dict),
            _f("body_info", dict),
            _f("character", str),
            _f("character_source", str),
            _f("character_toml", str, check=checks.text(checks.MAX_FILE_BYTES)),
            _f("character_toml_error", str),
            _f("character_sha256", str),
            _f("seed", int, check=checks.seed),
            _f("clock", str, check=_CODE),
            _f("rate", float, "Hz", check=checks.rate),
            _f("recognition", str, check=checks.member(RecognitionMode)),
            _f("max_seconds", float, "s", check=checks.time_limit),
            _f("body", str),
            _f("shapes_model", dict, check=checks.mapping("the shape model's description")),
            _f(
                "sync_flashes",
                list,
                "s",
                check=checks.list_of(checks.list_of(_FLASH, length=2), max_length=100),
            ),
            _f("scenario", str),
            _f("scenario_source", str),
            _f("scenario_toml", str, check=checks.text(checks.MAX_FILE_BYTES)),
            _f("scenario_sha256", str),
            _f("robot_config", str),
            _f("robot_config_values", dict),
            _f("command", list),
            _f("options", dict),
            _f("panel", dict),
            _f("app", str),
            _f("participant_id", str, check=_CODE),
            _f("guardian_consent", str),
            _f("consent_date", str, "YYYY-MM-DD"),
            _f("assent", str),
            _f("age_years", int, "years"),
            _f("age_band", str, "years"),
            _f("session_index", int),
            _f("shared", str),
            _f("study", dict),
            _f("condition", str, check=_CODE),
            _f("experimenter", str, check=_CODE),
            _f("study_mode", bool),
            _f("sync", bool),
        ),
    ),
    EventSpec(
        EventType.SYNC,
        (
            _f("which", str, required=True, check=_NAME),
            _f("name", str),
            _f("flashes", list, "s", required=True, check=_FLASHES),
        ),
    ),
    EventSpec(EventType.TOUCH_START),
    EventSpec(EventType.TOUCH_END, (_f("duration", float, "s", required=True, check=_DURATION),)),
    EventSpec(
        EventType.SHAPE,
        (
            _f(Key.SHAPE, str, "vocab.Shape", required=True, check=_NAME),
            _f(
                Key.CONFIDENCE,
                float,
                "0-1",
                required=True,
                check=checks.number(0, 1, what="a confidence"),
            ),
            _f(Key.WINDOW, str),
            _f(Key.POINTS, int, "positions"),
            _f(Key.WINDOW_START, float, "s"),
            _f(Key.WINDOW_END, float, "s"),
            _f(Key.PROVISIONAL, bool),
            _f(Key.REASON, str),
        ),
    ),
    EventSpec(
        EventType.PATH,
        (
            _f("source", str, required=True, check=checks.one_of(PATH_SOURCES)),
            _f("t0", float, "s", required=True, check=_TIME),
            _f("dt", list, "ms"),
            _f("dx", list, "counts"),
            _f("dy", list, "counts"),
            _f("complete", bool),
            _f("behavior_id", int, check=_ID),
            _f("wheels", list, "per mille"),
        ),
    ),
    EventSpec(EventType.PHASE, (_f("phase", str, "vocab.Phase", required=True, check=_NAME),)),
    EventSpec(EventType.STORY_END, (_f("story_seconds", float, "s", check=_TIME),)),
    EventSpec(
        EventType.BEHAVIOR_START,
        _behavior(
            _f(Key.TRIGGER, str, "Trigger"),
            _f("index", int),
            _f(Key.REASON, str),
            _f("drawn", str, "vocab.Shape"),
            _f("creative_share", float, "0-1"),
            _f("technique", str, "vocab.Technique"),
            _f(Key.SHAPE, str, "vocab.Shape"),
            _f("answered_with", str, "vocab.Shape"),
            _f("phase", str, "vocab.Phase"),
            _f("parts", list),
        ),
    ),
    EventSpec(EventType.BEHAVIOR_END, _behavior(_f(Key.OUTCOME, str, "Outcome"))),
    EventSpec(EventType.ERROR, (_f("where", str), _f("hook", str), _f("message", str))),
    EventSpec(
        EventType.SENSOR_LOST,
        (_DEVICE, _f(Key.REASON, str)),
    ),
    EventSpec(
        EventType.SENSOR_BACK,
        (
            _DEVICE,
            _f("name", str),
            _f("lost_seconds", float, "s"),
        ),
    ),
    EventSpec(
        EventType.SENSOR_DROPPED,
        (
            _DEVICE,
            _COUNTED,
        ),
    ),
    EventSpec(
        EventType.LATE_TICKS,
        (
            _COUNTED,
            _f(
                "late_ms",
                float,
                "ms",
                required=True,
                check=checks.number(0, 1e10, what="milliseconds"),
            ),
            _f("skipped", int, "ticks"),
            _f("stall", bool),
            _f("threshold_ms", float, "ms"),
        ),
    ),
    EventSpec(
        EventType.DEVICE_ERROR,
        (
            _DEVICE,
            _f("error", str, required=True, check=_NAME),
            _f("then", str),
        ),
    ),
    EventSpec(
        EventType.SESSION_END,
        (
            _f(Key.REASON, str, "EndReason"),
            _f("ticks", int, check=_COUNT),
            _f("story_seconds", float, "s", check=_TIME),
        ),
    ),
)

#: Every event type's declaration (docs/log-schema.md's field tables are tested against it).
EVENTS: Mapping[EventType, EventSpec] = MappingProxyType({s.type: s for s in _SPECS})


def shape_fields(
    shape: str,
    confidence: float,
    window: str,
    points: int,
    start: float,
    end: float,
) -> dict[str, Any]:
    """A ``shape`` event's fields, rounded as the log keeps them (one spelling for the
    planner's three kinds of window).

    Args:
        shape: the shape recognised (``none`` for no answer).
        confidence: the recogniser's confidence, 0–1.
        window: which part of the touch's path was classified (a `Window`).
        points: how many points.
        start: session time of the window's first point, in seconds.
        end: session time of its last point, in seconds.
    """
    return {
        Key.SHAPE.value: shape,
        Key.CONFIDENCE.value: round(confidence, 4),
        Key.WINDOW.value: window,
        Key.POINTS.value: points,
        Key.WINDOW_START.value: round(start, 6),
        Key.WINDOW_END.value: round(end, 6),
    }
