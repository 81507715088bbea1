"""The simulated body: a robot on a floor, moved by its wheels or by a child's hand.

The world integrates the wheel commands into the robot's position (through the inverse of
the wheel matrix), records the path it drove and the lights it showed, and plays a
simulated child's actions: hold, release, and strokes of the hand that move the robot. The
optical sensor reports the robot's motion as integer counts, as the real mouse sensor does,
whether the motion comes from the wheels or from the hand.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from yolo_robot.body.base import Body, Lights, OpticalSensor, TouchSensor, Wheels
from yolo_robot.color import OFF, LightState
from yolo_robot.kinematics import STOP, WheelCommand, body_velocity

__all__ = [
    "COUNTS_PER_METRE",
    "ROBOT_DIAMETER",
    "WHEEL_SPEED",
    "ChildAction",
    "SimBody",
    "SimWorld",
    "Stroke",
]

#: Optical sensor resolution in the simulation (about 100 counts per inch).
COUNTS_PER_METRE = 4000.0
#: A wheel's floor speed at full duty, m/s.
WHEEL_SPEED = 0.30
#: The robot's diameter, m (for drawing it to scale).
ROBOT_DIAMETER = 0.12


@dataclass(frozen=True)
class Stroke:
    """A movement of the child's hand: positions (counts) relative to its start, over time."""

    times: Sequence[float]
    points: Sequence[tuple[float, float]]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.points) or not self.times:
            raise ValueError("a stroke needs as many times as points, at least one")

    @property
    def duration(self) -> float:
        return self.times[-1]

    def at(self, t: float) -> tuple[float, float]:
        """Hand offset at ``t`` seconds into the stroke (linear between samples)."""
        if t <= self.times[0]:
            return self.points[0]
        if t >= self.times[-1]:
            return self.points[-1]
        i = bisect.bisect_right(self.times, t)
        t0, t1 = self.times[i - 1], self.times[i]
        (x0, y0), (x1, y1) = self.points[i - 1], self.points[i]
        f = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
        return (x0 + (x1 - x0) * f, y0 + (y1 - y0) * f)


@dataclass(frozen=True)
class ChildAction:
    """One thing the simulated child does at a session time: hold, release or stroke."""

    at: float
    do: str
    stroke: Stroke | None = None


@dataclass
class SimWorld:
    """The floor, the robot on it, and the child's hand."""

    actions: list[ChildAction] = field(default_factory=list)
    x: float = 0.0
    y: float = 0.0
    now: float = 0.0
    touched: bool = False
    command: WheelCommand = STOP
    light: LightState = OFF
    trail: list[tuple[float, float, float]] = field(default_factory=list)
    #: Parallel to ``trail``: True where a hand moved the robot (it was held), False where
    #: its wheels drove it (the panel draws the two in different colours).
    trail_by_hand: list[bool] = field(default_factory=list)
    lights_log: list[tuple[float, LightState]] = field(default_factory=list)
    _next: int = 0
    _stroke: Stroke | None = None
    _stroke_start: float = 0.0
    _stroke_origin: tuple[float, float] = (0.0, 0.0)
    _counts: tuple[float, float] = (0.0, 0.0)
    _reported: tuple[int, int] = (0, 0)

    def __post_init__(self) -> None:
        self.actions = sorted(self.actions, key=lambda a: a.at)
        self.trail.append((0.0, self.x, self.y))
        self.trail_by_hand.append(False)

    def advance(self, now: float) -> None:
        """Move the world to ``now``: wheels first, then the child's actions due by then."""
        dt = max(now - self.now, 0.0)
        if dt > 0 and not self.touched and not self.command.is_stopped:
            vx, vy, _ = body_velocity(self.command, WHEEL_SPEED)
            self._move_to(self.x + vx * dt, self.y + vy * dt)
        self.now = now
        while self._next < len(self.actions) and self.actions[self._next].at <= now + 1e-9:
            self._apply(self.actions[self._next])
            self._next += 1
        if self._stroke is not None:
            ox, oy = self.stroke_offset(now)
            self._move_to(
                self._stroke_origin[0] + ox / COUNTS_PER_METRE,
                self._stroke_origin[1] + oy / COUNTS_PER_METRE,
            )
            if now - self._stroke_start >= self._stroke.duration:
                self._stroke = None

    def stroke_offset(self, now: float) -> tuple[float, float]:
        assert self._stroke is not None
        return self._stroke.at(now - self._stroke_start)

    def _apply(self, action: ChildAction) -> None:
        if action.do == "hold":
            self.touched = True
        elif action.do == "release":
            self.touched = False
            self._stroke = None
        elif action.do == "stroke" and action.stroke is not None:
            self._stroke = action.stroke
            self._stroke_start = action.at
            self._stroke_origin = (self.x, self.y)

    def _move_to(self, x: float, y: float) -> None:
        cx, cy = self._counts
        self._counts = (cx + (x - self.x) * COUNTS_PER_METRE, cy + (y - self.y) * COUNTS_PER_METRE)
        if math.hypot(x - self.trail[-1][1], y - self.trail[-1][2]) >= 0.001:
            self.trail.append((self.now, x, y))
            self.trail_by_hand.append(self.touched)
        self.x, self.y = x, y

    def take_counts(self) -> tuple[int, int]:
        """Whole sensor counts since the last call; fractions carry over, so nothing drifts."""
        total = (round(self._counts[0]), round(self._counts[1]))
        delta = (total[0] - self._reported[0], total[1] - self._reported[1])
        self._reported = total
        return delta

    def show(self, state: LightState) -> None:
        if state != self.light:
            self.light = state
            self.lights_log.append((self.now, state))

    # Interactive use (the web panel): the hand acts now rather than from a script.
    def hold(self) -> None:
        self.touched = True

    def release(self) -> None:
        self.touched = False
        self._stroke = None

    def nudge(self, dx_counts: float, dy_counts: float) -> None:
        """Move the robot by a hand movement given in sensor counts."""
        self._move_to(self.x + dx_counts / COUNTS_PER_METRE, self.y + dy_counts / COUNTS_PER_METRE)


class SimTouch(TouchSensor):
    def __init__(self, world: SimWorld) -> None:
        self.world = world

    def is_touched(self) -> bool:
        return self.world.touched


class SimOptical(OpticalSensor):
    def __init__(self, world: SimWorld) -> None:
        self.world = world

    def read_motion(self) -> tuple[int, int]:
        return self.world.take_counts()


class SimWheels(Wheels):
    def __init__(self, world: SimWorld) -> None:
        self.world = world

    def drive(self, command: WheelCommand) -> None:
        self.world.command = command


class SimLights(Lights):
    def __init__(self, world: SimWorld) -> None:
        self.world = world

    def show(self, state: LightState) -> None:
        self.world.show(state)


class SimBody(Body):
    """A body whose four devices act on one ``SimWorld``."""

    def __init__(self, world: SimWorld | None = None) -> None:
        self.world = world or SimWorld()
        super().__init__(
            touch=SimTouch(self.world),
            optical=SimOptical(self.world),
            wheels=SimWheels(self.world),
            lights=SimLights(self.world),
            name="sim",
        )

    def advance(self, now: float) -> None:
        self.world.advance(now)
