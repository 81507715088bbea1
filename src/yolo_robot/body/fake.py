"""A fake body for unit tests: inputs set by the test, outputs recorded with their time."""

from __future__ import annotations

from dataclasses import dataclass, field

from yolo_robot.body.base import Body, Lights, OpticalSensor, TouchSensor, Wheels
from yolo_robot.color import OFF, LightState
from yolo_robot.kinematics import STOP, WheelCommand

__all__ = ["FakeBody", "FakeLights", "FakeOptical", "FakeTouch", "FakeWheels"]


class FakeTouch(TouchSensor):
    def __init__(self) -> None:
        self.touched = False

    def is_touched(self) -> bool:
        return self.touched


class FakeOptical(OpticalSensor):
    def __init__(self) -> None:
        self.pending: list[tuple[int, int]] = []
        self.present = True

    def push(self, dx: int, dy: int) -> None:
        self.pending.append((dx, dy))

    def read_motion(self) -> tuple[int, int]:
        dx = sum(p[0] for p in self.pending)
        dy = sum(p[1] for p in self.pending)
        self.pending.clear()
        return (dx, dy) if self.present else (0, 0)

    @property
    def available(self) -> bool:
        return self.present


class FakeWheels(Wheels):
    def __init__(self) -> None:
        self.command: WheelCommand = STOP
        self.history: list[WheelCommand] = []

    def drive(self, command: WheelCommand) -> None:
        self.command = command
        self.history.append(command)


class FakeLights(Lights):
    def __init__(self) -> None:
        self.state: LightState = OFF
        self.history: list[LightState] = []

    def show(self, state: LightState) -> None:
        self.state = state
        self.history.append(state)


@dataclass
class FakeBody(Body):
    """A body whose devices are fakes; ``now`` is the last session time it was given."""

    touch: FakeTouch = field(default_factory=FakeTouch)
    optical: FakeOptical = field(default_factory=FakeOptical)
    wheels: FakeWheels = field(default_factory=FakeWheels)
    lights: FakeLights = field(default_factory=FakeLights)
    name: str = "fake"
    now: float = 0.0

    def advance(self, now: float) -> None:
        self.now = now
