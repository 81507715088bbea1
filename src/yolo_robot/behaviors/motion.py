"""Movement behaviours (spec §3) and the registry of movement paths.

A movement is a path of direction vectors; one repetition drives each vector in turn for
``seconds / len(path)`` at the behaviour's speed. Paths come from a registry of functions of
the ``StartContext``, so a movement can depend on what just happened (the child's own path,
for instance) and new movements plug in with ``register_movement``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from yolo_robot.behaviors.base import STILL, Motion, Output, SimpleBehavior, StartContext
from yolo_robot.behaviors.schema import (
    REPEAT_PARAMS,
    BehaviorKind,
    Param,
    register_behavior_kind,
)
from yolo_robot.checks import name_key, number, one_of
from yolo_robot.errors import BehaviorError
from yolo_robot.kinematics import MAX_SPEED, clip_speed
from yolo_robot.vocab import SHAPE_WORDS, Direction, Shape, shape_name_problem

__all__ = ["MOVE", "MOVEMENTS", "Move", "MovementPath", "register_movement"]

Vector = tuple[float, float]
#: StartContext -> the direction vectors of one forward repetition
MovementPath = Callable[[StartContext], Sequence[Vector]]


def _fixed(vectors: Sequence[Vector]) -> MovementPath:
    frozen = tuple((float(x), float(y)) for x, y in vectors)

    def path(ctx: StartContext) -> Sequence[Vector]:
        return frozen

    return path


_TAU = 2.0 * math.pi

MOVEMENTS: dict[str, MovementPath] = {
    "straight": _fixed([(1, 0)]),
    "spikes": _fixed([(1, 1), (1, -1)]),
    "rect": _fixed([(1, 0), (0, 1), (1, 0), (0, -1)]),
    "forward_and_back": _fixed([(1, 0), (-1, 0)]),
    "circle": _fixed([(math.cos(_TAU * i / 24), math.sin(_TAU * i / 24)) for i in range(24)]),
    "loops": _fixed(
        [(20 * math.cos(_TAU * i / 24) - 16, 20 * math.sin(_TAU * i / 24)) for i in range(24)]
    ),
    "curved": _fixed([(3.33, 20 * math.sin(_TAU * i / 24)) for i in range(48)]),
}


normalise_movement = name_key

#: The plain words of a path that is no shape of the child's (the others are the shape's).
PATH_WORDS = {"echo": "replay the child's own path"}


def path_words(name: str) -> str:
    """A path as a parent reads it: the shape's word ("zig-zag" for ``spikes``), else
    :data:`PATH_WORDS`, else the registered name."""
    try:
        return SHAPE_WORDS[Shape.parse(name)]
    except ValueError:
        return PATH_WORDS.get(name, name.replace("_", " "))


def register_movement(name: str, path: MovementPath) -> None:
    """Add a movement kind; its name is then valid in character files.

    Args:
        name: the movement's name in files (``Zig-Zag`` is ``zig_zag``); a taken name is refused.
        path: ``path(ctx)``: the (x, y) vectors of one repetition, driven one after another, from
            the `StartContext`.
    """
    key = normalise_movement(name)
    if key in MOVEMENTS:
        raise BehaviorError(f"movement {key!r} exists already")
    MOVEMENTS[key] = path


#: What a move asks for when it is not moving (one value: outputs never change).
_NO_OUTPUT = Output(None, STILL)


class Move(SimpleBehavior):
    """Drive a movement shape at a speed (percent, clipped to 0–90), in a direction.

    Args:
        shape: the movement: ``straight``, ``spikes``, ``rect``, ``circle``, ``loops``, ``curved``,
            ``forward_and_back``, ``echo`` or a registered one.
        speed: percent of the wheels' top speed (clipped to 0–90).
        direction: ``forward``, ``reverse`` or ``alternating`` (every other repetition reversed).
        repetitions: how many times; 0 repeats until interrupted.
        seconds: the length of one repetition.
        name: its name in the log; by default ``move.SHAPE``.
    """

    def __init__(
        self,
        shape: str,
        speed: float = 50.0,
        direction: Direction | str = Direction.FORWARD,
        repetitions: int = 1,
        seconds: float = 1.0,
        *,
        name: str | None = None,
    ) -> None:
        v = MOVE.check(
            {
                "shape": shape,
                "speed": speed,
                "direction": direction,
                "repetitions": repetitions,
                "seconds": seconds,
            }
        )
        key: str = v["shape"]
        self.direction: Direction = v["direction"]
        self.shape = key
        self.requested_speed: float = v["speed"]
        self.speed = clip_speed(self.requested_speed)
        repetitions, seconds = v["repetitions"], v["seconds"]
        self._path = MOVEMENTS[key]
        self._memo: tuple[StartContext, bool, Sequence[Vector]] | None = None
        super().__init__(repetitions, seconds, name)

    def default_name(self) -> str:
        return f"move.{self.shape}"

    def vectors(self, rep: int, ctx: StartContext) -> Sequence[Vector]:
        """The vectors of repetition ``rep``: REVERSE negates and reverses the path.

        A run's context never changes, so the path of the last (context, direction) is
        kept: sampling at 50 Hz must not rebuild a path (echo's can be thousands long).

        Args:
            rep: the repetition, from 0.
            ctx: what the world was like when the behaviour started (echo's path).
        """
        reverse = self.direction is Direction.REVERSE or (
            self.direction is Direction.ALTERNATING and rep % 2 == 1
        )
        memo = self._memo
        if memo is not None and memo[0] is ctx and memo[1] == reverse:
            return memo[2]
        path = self._path(ctx)
        if reverse:
            path = [(-x, -y) for x, y in reversed(path)]
        self._memo = (ctx, reverse, path)
        return path

    def sample(self, t: float, ctx: StartContext) -> Output:
        if self.is_over(t) or t < 0:
            return _NO_OUTPUT
        rep, frac = self.split(t)
        path = self.vectors(rep, ctx)
        if not path:
            return _NO_OUTPUT
        i = min(math.floor(frac * len(path) + 1e-9), len(path) - 1)
        x, y = path[i]
        return Output(None, Motion(x, y, self.speed))

    def describe(self) -> dict[str, object]:
        return MOVE.describe(self)


def _value(d: Direction) -> str:
    return d.value


#: A registered movement's name; a page word or a near miss is told its file name.
_movement = one_of(MOVEMENTS, explain=lambda value: shape_name_problem(value, MOVEMENTS))


MOVE = register_behavior_kind(
    BehaviorKind(
        "move",
        Move,
        (
            Param(
                "shape",
                _movement,
                label="Path",
                doc="the movement's path",
                type="text",
                range=", ".join([*MOVEMENTS, "echo"]) + " (or a registered movement)",
                hint="the path it drives",
                words=path_words,
                log_key="move",
            ),
            Param(
                "speed",
                number(0, 1000),
                50.0,
                label="Speed",
                doc="percent of full speed (driven at most 90)",
                type="number",
                range="0–1000",
                hint=f"percent of full speed, 0–{MAX_SPEED:g} (more is driven at {MAX_SPEED:g})",
                attr="requested_speed",
                log_attr="speed",
            ),
            Param(
                "direction",
                Direction.parse,
                "forward",
                label="Direction",
                doc="forward, reverse (backwards along the path), or alternating",
                type="text",
                range=", ".join(d.value for d in Direction),
                to_file=_value,
                to_log=_value,
            ),
            *REPEAT_PARAMS,
        ),
        doc="A movement.",
        label="Move",
        order=1,
    )
)
