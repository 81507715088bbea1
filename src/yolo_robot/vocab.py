"""The words of YOLO's world (spec §2): shapes, directions, story phases, techniques, roles.

Values are the lower-case snake_case spellings used in character files and logs; parsing
also accepts hyphens and any case, so ``"Forward-And-Back"`` reads as FORWARD_AND_BACK.
"""

from __future__ import annotations

from enum import Enum
from typing import Self, TypeVar

__all__ = ["Direction", "Phase", "Role", "Shape", "Technique", "parse_enum"]


class _Word(str, Enum):  # noqa: UP042 - StrEnum changes format() and str() of members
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

    def __str__(self) -> str:
        return str(self.value)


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


_W = TypeVar("_W", bound=_Word)


def parse_enum(kind: type[_W], value: object) -> _W:
    """Parse ``value`` as a member of ``kind`` (a function form for map/key use)."""
    return kind.parse(value)
