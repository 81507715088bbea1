"""Behaviours as pure functions of elapsed time.

A behaviour never touches hardware and has no clock of its own: ``sample(t, ctx)`` says
what the robot should show ``t`` seconds after the behaviour started, given the
``StartContext`` captured at that start (what the lights showed, the path the child just
made). So a test can ask "what colour at t = 1.25 s" and get one exact answer, and the same
code drives the real robot, the simulator and the browser.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field

from yolo_robot.color import OFF, LightState

__all__ = ["STILL", "Behavior", "Motion", "Output", "StartContext"]


@dataclass(frozen=True, slots=True)
class Motion:
    """A desired motion in the floor plane: direction (x, y) and speed in percent.

    Args:
        x: the direction's x component in the floor plane.
        y: the direction's y component in the floor plane.
        speed: percent of the wheels' top speed.
    """

    x: float = 0.0
    y: float = 0.0
    speed: float = 0.0

    @property
    def is_still(self) -> bool:
        return self.speed <= 0.0 or (self.x == 0.0 and self.y == 0.0)


STILL = Motion()


@dataclass(frozen=True, slots=True)
class Output:
    """What a behaviour asks for at one instant; ``light=None`` leaves the lights alone.

    Args:
        light: the lights to show; None leaves them as they are.
        motion: the motion to drive.
    """

    light: LightState | None = None
    motion: Motion = STILL


@dataclass(frozen=True, slots=True)
class StartContext:
    """What the world was like when a behaviour started (captured then, not when built).

    Args:
        light: what the lights showed when the behaviour started.
        path: the child's path of the touch just ended, in the floor plane (for echo).
    """

    light: LightState = OFF
    path: Sequence[tuple[float, float]] = field(default_factory=tuple)


class Behavior(ABC):
    """Something the robot expresses for a while: light, movement, or both at once."""

    name: str

    @property
    @abstractmethod
    def total_duration(self) -> float:
        """Seconds until the behaviour is over (``math.inf`` when it repeats forever)."""

    def is_over(self, t: float) -> bool:
        """Whether it is over ``t`` seconds after start.

        Args:
            t: seconds since the behaviour started.
        """
        return t >= self.total_duration

    @property
    def is_empty(self) -> bool:
        """True for a behaviour that does nothing (an empty composition)."""
        return False

    @abstractmethod
    def sample(self, t: float, ctx: StartContext) -> Output:
        """The output ``t`` seconds after start; past the end, what it leaves behind.

        Args:
            t: seconds since the behaviour started.
            ctx: what the world was like when it started (the lights, the child's path).
        """

    def end_output(self, t: float, ctx: StartContext) -> Output:
        """What the behaviour leaves when it finishes or is interrupted at ``t``.

        Args:
            t: seconds since start when it ends.
            ctx: what the world was like when it started (the lights, the child's path).
        """
        return self.sample(max(t, self.total_duration), ctx)

    @property
    def parts(self) -> tuple[Behavior, ...]:
        """The simple behaviours this one is made of (itself, for a simple one)."""
        return (self,)

    def __add__(self, other: Behavior) -> Behavior:
        from yolo_robot.behaviors.composed import Composed

        return Composed([*self.parts, *other.parts])

    def describe(self) -> dict[str, object]:
        """A plain description for logs and the web panel."""
        return {"name": self.name}


class SimpleBehavior(Behavior):
    """A behaviour with repetitions (0 = forever) of a fixed duration each."""

    def __init__(self, repetitions: int, seconds: float, name: str | None) -> None:
        from yolo_robot.errors import BehaviorError

        if isinstance(repetitions, bool) or not isinstance(repetitions, int) or repetitions < 0:
            raise BehaviorError(f"repetitions must be a whole number ≥ 0, got {repetitions!r}")
        if (
            isinstance(seconds, bool)
            or not isinstance(seconds, int | float)
            or not math.isfinite(seconds)
            or seconds <= 0
        ):
            raise BehaviorError(f"seconds must be a number > 0, got {seconds!r}")
        from yolo_robot.checks import MAX_STORY_SECONDS

        if repetitions * seconds > MAX_STORY_SECONDS:
            raise BehaviorError(
                f"{repetitions} repetitions of {seconds:g} s last longer than the longest "
                f"story ({MAX_STORY_SECONDS:g} s): use fewer, or 0 to repeat until interrupted"
            )
        self.repetitions = repetitions
        self.seconds = float(seconds)
        self._total = math.inf if repetitions == 0 else repetitions * self.seconds
        self.name = name or self.default_name()

    def default_name(self) -> str:
        return type(self).__name__.lower()

    @property
    def total_duration(self) -> float:
        return self._total

    def is_over(self, t: float) -> bool:
        return t >= self._total

    def split(self, t: float) -> tuple[int, float]:
        """(repetition index, fraction 0–1 of that repetition) at time ``t``."""
        if t <= 0:
            return (0, 0.0)
        k = t / self.seconds
        rep = math.floor(k + 1e-9)
        frac = max(k - rep, 0.0)
        if self.repetitions and rep >= self.repetitions:
            return (self.repetitions - 1, 1.0)
        return (rep, frac)
