"""The words of YOLO's world (spec §2): shapes, directions, story phases, techniques, roles.

Values are the lower-case snake_case spellings used in character files and logs; parsing
also accepts hyphens and any case, so ``"Forward-And-Back"`` reads as FORWARD_AND_BACK.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping
from enum import StrEnum
from types import MappingProxyType
from typing import Self, TypeVar

__all__ = [
    "A_SHAPE_WORDS",
    "SHAPE_WORDS",
    "Direction",
    "Phase",
    "Profile",
    "RecognitionMode",
    "Role",
    "Shape",
    "Technique",
    "parse_enum",
    "shape_name_problem",
]


class _Word(StrEnum):
    """A vocabulary word; parses leniently and lists its members in errors."""

    @classmethod
    def parse(cls, value: object) -> Self:
        if isinstance(value, cls):
            return value
        if not isinstance(value, str):
            raise ValueError(f"{value!r} is not one of {cls.choices()}")
        key = value.strip().lower().replace("-", "_").replace(" ", "_")
        for member in cls:
            if member.value == key:
                return member
        raise ValueError(f"{value!r} is not one of {cls.choices()}")

    @classmethod
    def choices(cls) -> str:
        return ", ".join(m.value for m in cls)


class Shape(_Word):
    """A movement pattern: what the child drew, or what the robot drives."""

    SPIKES = "spikes"
    CURVED = "curved"
    LOOPS = "loops"
    STRAIGHT = "straight"
    RECT = "rect"
    CIRCLE = "circle"
    FORWARD_AND_BACK = "forward_and_back"
    NONE = "none"

    @classmethod
    def drawable(cls) -> tuple[Shape, ...]:
        """All real shapes (everything but NONE)."""
        return tuple(s for s in cls if s is not cls.NONE)

    @classmethod
    def parse(cls, value: object) -> Self:
        """As every word parses, but a page word or a near miss gets a hint in the error.

        Args:
            value: a shape's name as files, logs or pages spell it.
        """
        try:
            return super().parse(value)
        except ValueError:
            raise ValueError(shape_name_problem(value, cls.choices().split(", "))) from None

    @property
    def word(self) -> str:
        """What the page calls it ("zig-zag" for ``spikes``)."""
        return SHAPE_WORDS[self]

    @property
    def a_word(self) -> str:
        """The page's word with its article ("a zig-zag")."""
        return A_SHAPE_WORDS.get(self, self.word)


#: The page's (and families') word for each shape; files and logs use the values. The page's
#: own tables (web/static/words.js ``SHAPE``, ``A_SHAPE``) are tested to equal these.
SHAPE_WORDS: Mapping[Shape, str] = MappingProxyType(
    {
        Shape.SPIKES: "zig-zag",
        Shape.CURVED: "wave",
        Shape.LOOPS: "loops",
        Shape.STRAIGHT: "straight line",
        Shape.RECT: "rectangle",
        Shape.CIRCLE: "circle",
        Shape.FORWARD_AND_BACK: "forward-and-back",
        Shape.NONE: "no clear shape",
    }
)
A_SHAPE_WORDS: Mapping[Shape, str] = MappingProxyType(
    {
        Shape.SPIKES: "a zig-zag",
        Shape.CURVED: "a wave",
        Shape.LOOPS: "loops",
        Shape.STRAIGHT: "a straight line",
        Shape.RECT: "a rectangle",
        Shape.CIRCLE: "a circle",
        Shape.FORWARD_AND_BACK: "a forward-and-back",
    }
)


def _squash(text: str) -> str:
    return re.sub(r"[^a-z0-9]", "", text.lower())


def shape_name_problem(value: object, names: Iterable[str]) -> str:
    """Why ``value`` is not one of the shape ``names``, with a way out: the file's name of a
    page word (``'zigzag' is not a shape name: the zig-zag is spikes``), else the nearest
    name (``'loop' is not one of ...; did you mean loops?``)."""
    allowed = list(names)
    shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:59] + "…"
    if isinstance(value, str):
        squashed = _squash(value)
        for shape, word in SHAPE_WORDS.items():
            named = shape is not Shape.NONE and shape.value in allowed
            if named and squashed and squashed == _squash(word):
                return f"{shown} is not a shape name: the {word} is {shape.value}"
        key = value.strip().lower().replace("-", "_").replace(" ", "_")
        words = {SHAPE_WORDS[s]: s.value for s in Shape.drawable() if s.value in allowed}
        near = difflib.get_close_matches(key, [*allowed, *words], n=1, cutoff=0.6)
        if near:
            name = words.get(near[0], near[0])
            return f"{shown} is not one of {', '.join(allowed)}; did you mean {name}?"
    return f"{shown} is not one of {', '.join(allowed)}"


class Direction(_Word):
    FORWARD = "forward"
    REVERSE = "reverse"
    ALTERNATING = "alternating"


class Phase(_Word):
    """Story-arc phases, in story order (NONE before the story starts)."""

    NONE = "none"
    RISING_ACTION = "rising_action"
    CLIMAX = "climax"
    FALLING_ACTION = "falling_action"

    @classmethod
    def story(cls) -> tuple[Phase, Phase, Phase]:
        return (cls.RISING_ACTION, cls.CLIMAX, cls.FALLING_ACTION)


class Technique(_Word):
    MIRROR = "mirror"
    CONTRAST = "contrast"


class Profile(_Word):
    """The three profiles of a character (spec §4), each a table of its file."""

    GENERAL = "general"
    SOCIAL = "social"
    CREATIVITY = "creativity"


class RecognitionMode(_Word):
    """What the answer after a release recognises (a character's ``general.recognition``,
    the log header's ``recognition``)."""

    #: The touch's whole path (its last ``GestureLimits.seconds``): the default.
    GESTURE = "gesture"
    #: The original's 3 s windows and the rest, to replicate the published study.
    WINDOWS = "windows"


class Role(_Word):
    """Why a behaviour runs: the profile slot it came from."""

    HELLO = "hello"
    GOODBYE = "goodbye"
    PUPPETEER = "puppeteer"
    IDLE = "idle"
    ATTENTION = "attention"
    SOCIAL = "social"
    CREATIVITY = "creativity"
    MANUAL = "manual"
    SYNC = "sync"


_W = TypeVar("_W", bound=_Word)


def parse_enum(kind: type[_W], value: object) -> _W:
    """Parse ``value`` as a member of ``kind`` (a function form for map/key use)."""
    return kind.parse(value)
