"""Plain words for families: one short line per log record, or ``None`` for noise.

The log speaks to researchers (``role``, ``trigger``, arrays of sensor counts); a parent
watching a child play needs "You drew a zig-zag (3.2 s)" and "YOLO mirrored your
zig-zag". This is the one place those lines are made: the panel sends each event with its
line (``"words"``), and ``simulate`` and ``make story`` print them. A line is at most
`MAX_WORDS` characters, holds no lists of numbers, and names from files are escaped;
records a family should not see (``path``, a behaviour's end, a shape still being drawn)
give ``None``. Shapes are named as the page names them (`yolo_robot.vocab.SHAPE_WORDS`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

from yolo_robot.checks import escape
from yolo_robot.events import FAULT_TYPES, EndReason, EventType, Key, SocialReason, Trigger, Window
from yolo_robot.vocab import Phase, Role, Shape, Technique

__all__ = ["END_WORDS", "MAX_WORDS", "PHASE_WORDS", "SILENT", "share_words", "words"]

#: The longest line `words` gives.
MAX_WORDS = 160

#: A story phase as a family reads it, when it begins.
PHASE_WORDS: Mapping[str, str] = {
    Phase.RISING_ACTION: "The story begins (rising action)",
    Phase.CLIMAX: "The story reaches its climax",
    Phase.FALLING_ACTION: "The story winds down (falling action)",
}

#: Why a session ended (``session_end.reason``), in words.
END_WORDS: Mapping[str, str] = {
    EndReason.STORY_END: "the story is finished",
    EndReason.PANEL_STOP: "stopped from the panel",
    EndReason.HUB_STOP: "stopped from the classroom panel",
    EndReason.RESTART: "a new session was started",
    EndReason.SHUTDOWN: "the server stopped",
    EndReason.TIME_LIMIT: "the time limit was reached",
    EndReason.INTERRUPTED: "stopped",
    EndReason.SIGINT: "stopped (Ctrl-C)",
    EndReason.SIGTERM: "stopped",
    EndReason.SIGQUIT: "stopped",
    EndReason.SIGHUP: "stopped (its terminal closed)",
    EndReason.REPLAY_END: "the replay finished",
    EndReason.REPLAY_STOPPED: "the replay was stopped",
}

#: Why a shape is ``none`` (``shape.reason``), in words.
_NO_SHAPE: Mapping[str, str] = {
    "too_short": "YOLO saw no shape: the movement was too short",
    "too_small": "YOLO saw no shape: the movement was too small",
    "unsure": "YOLO was not sure what you drew",
}

_ROLE_WORDS: Mapping[str, str] = {
    Role.HELLO: "YOLO says hello",
    Role.GOODBYE: "YOLO says goodbye",
    Role.IDLE: "YOLO waits for you",
    Role.ATTENTION: "YOLO calls you to come and play",
}


def _shape(value: Any) -> Shape | None:
    try:
        return Shape.parse(value)
    except ValueError:
        return None


def _word(value: Any) -> str:
    shape = _shape(value)
    return shape.word if shape is not None else escape(str(value)).replace("_", " ")


def _a_word(value: Any) -> str:
    shape = _shape(value)
    return shape.a_word if shape is not None else escape(str(value)).replace("_", " ")


def _number(value: Any) -> float | None:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    return None


_COUNTS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def share_words(share: float) -> str:
    """How often a shape gets a shape answer, in words a family reads: ``0.5`` → "about
    half the time", ``0.9`` → "nine times in ten"; a share no small fraction says closely
    (0.95) in percent.

    Args:
        share: a fraction, 0–1 (a character's ``creative_share``).
    """
    if share <= 0:
        return "never"
    if share >= 1:
        return "every time"
    f = Fraction(share).limit_denominator(10)
    if abs(float(f) - share) > 0.005 or f.denominator == 1:
        return f"about {round(share * 100):d} % of the time"
    if f == Fraction(1, 2):
        return "about half the time"
    n, d = _COUNTS[f.numerator - 1], _COUNTS[f.denominator - 1]
    return f"{n} time in {d}" if f.numerator == 1 else f"{n} times in {d}"


def _social(r: Mapping[str, Any]) -> str:
    reason = r.get(Key.REASON)
    if reason == SocialReason.CHANCE:
        share = _number(r.get("creative_share"))
        if share is None:
            return "This time YOLO answered with a friendly move"
        if share <= 0:
            return "YOLO answered with a friendly move: it never answers with a shape"
        return (
            "This time YOLO answered with a friendly move: it answers with your shape "
            f"{share_words(share)}"
        )
    if reason == SocialReason.NO_ANSWER:
        return (
            f"YOLO answered your {_word(r.get('drawn'))} with a friendly move: it has no "
            "shape answer for it in this part of the story"
        )
    if reason == SocialReason.NO_SHAPE:
        return "YOLO answered your touch with a friendly move (it saw no clear shape)"
    return "YOLO answered your touch with a friendly move"


def _behavior_start(r: Mapping[str, Any]) -> str | None:
    role = r.get(Key.ROLE)
    if role == Role.CREATIVITY:
        if r.get("technique") == Technique.CONTRAST:
            return (
                f"YOLO answered your {_word(r.get(Key.SHAPE))} with "
                f"{_a_word(r.get('answered_with'))}: a surprise (contrast)"
            )
        return f"YOLO mirrored your {_word(r.get(Key.SHAPE))}"
    if role == Role.SOCIAL:
        return _social(r)
    if role == Role.MANUAL or r.get(Key.TRIGGER) == Trigger.MANUAL:
        return f"YOLO plays {escape(str(r.get('name', 'a behaviour')))} (chosen by hand)"
    return _ROLE_WORDS.get(str(role))


def _shape_line(r: Mapping[str, Any]) -> str | None:
    if r.get(Key.PROVISIONAL):
        return None  # still being drawn: the shape card shows it, the answer comes later
    shape = _shape(r.get(Key.SHAPE))
    if shape is None or shape is Shape.NONE:
        return _NO_SHAPE.get(str(r.get(Key.REASON)), "YOLO saw no clear shape")
    if r.get(Key.WINDOW) != Window.GESTURE:
        return f"YOLO saw {shape.a_word}"
    start, end = _number(r.get(Key.WINDOW_START)), _number(r.get(Key.WINDOW_END))
    took = f" ({end - start:.1f} s)" if start is not None and end is not None else ""
    return f"You drew {shape.a_word}{took}"


def _touch_end(r: Mapping[str, Any]) -> str:
    d = _number(r.get("duration"))
    return "You let go of YOLO" + (f" after {d:.1f} s" if d is not None else "")


def _session_end(r: Mapping[str, Any]) -> str:
    reason = str(r.get(Key.REASON, ""))
    return f"The session ended: {END_WORDS.get(reason, escape(reason).replace('_', ' '))}"


def _error(r: Mapping[str, Any]) -> str:
    where = "shape recogniser" if r.get("where") == "recognizer" else str(r.get("where", ""))
    return f"Something went wrong in the {escape(where)}; YOLO goes on (see the log)"


_LINES: Mapping[str, Callable[[Mapping[str, Any]], str | None]] = {
    EventType.SESSION_START: lambda r: (
        f"A new session with {escape(str(r.get('character', 'YOLO')))}"
    ),
    EventType.SYNC: lambda r: "YOLO flashes its video-sync lights",
    EventType.TOUCH_START: lambda r: "You picked YOLO up",
    EventType.TOUCH_END: _touch_end,
    EventType.SHAPE: _shape_line,
    EventType.PHASE: lambda r: PHASE_WORDS.get(str(r.get("phase"))),
    EventType.BEHAVIOR_START: _behavior_start,
    EventType.STORY_END: lambda r: "The story is over",
    EventType.SESSION_END: _session_end,
    EventType.ERROR: _error,
}


#: The event types a family is not shown (raw movement, a behaviour's end, the robot's
#: faults); every other declared type has a line above (tests/core/test_wording.py).
SILENT: frozenset[EventType] = frozenset({EventType.PATH, EventType.BEHAVIOR_END}) | FAULT_TYPES


def words(record: Mapping[str, Any]) -> str | None:
    """One log record as a short plain line for families, or ``None`` when it is noise
    (a ``path``, a behaviour's end, a provisional shape, a type this does not know).

    Args:
        record: a log record (a line of the session's JSONL log, as a dict).
    """
    make = _LINES.get(str(record.get("type")))
    line = make(record) if make is not None else None
    if line is None:
        return None
    return line if len(line) <= MAX_WORDS else line[: MAX_WORDS - 1] + "…"
