"""What the planner needs of a shape recogniser: a path in, a shape and a confidence out."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from yolo_robot.vocab import Shape

__all__ = ["UNKNOWN", "FixedRecognizer", "Point", "Recognition", "Recognizer", "reportable_shapes"]

Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class Recognition:
    """A recogniser's answer; ``shape`` is Shape.NONE when it cannot tell."""

    shape: Shape
    confidence: float

    @property
    def recognised(self) -> bool:
        return self.shape is not Shape.NONE


UNKNOWN = Recognition(Shape.NONE, 0.0)


@runtime_checkable
class Recognizer(Protocol):
    """Classifies a movement path (positions in optical-sensor counts).

    Implementations never raise because of the path: too little motion, degenerate or
    non-finite input gives ``Recognition(Shape.NONE, confidence)``. An exception is a bug
    in the recogniser (the planner logs it as an ``error`` event and carries on).
    """

    def classify(self, points: Sequence[Point]) -> Recognition: ...


class FixedRecognizer:
    """A recogniser that answers the same shape for any path with enough points.

    For tests and demos that need the planner's shape rules without a trained model.
    """

    def __init__(self, shape: Shape, confidence: float = 1.0, min_points: int = 2) -> None:
        self.shape = shape
        self.confidence = confidence
        self.min_points = min_points
        self.calls: list[int] = []

    def classify(self, points: Sequence[Point]) -> Recognition:
        self.calls.append(len(points))
        if len(points) < self.min_points:
            return UNKNOWN
        return Recognition(self.shape, self.confidence)


def reportable_shapes(recognizer: object) -> tuple[Shape, ...]:
    """The shapes ``recognizer`` can answer: its ``shapes`` (a model file's classes, e.g.
    the robot model's five), else every drawable shape. What ``check``'s warnings and the
    planner go by: a shape the model in use never reports never gets its answer."""
    shapes = getattr(recognizer, "shapes", None)
    if shapes is None:
        return tuple(Shape.drawable())
    return tuple(shapes)
