"""What the planner needs of a shape recogniser: a path in, a shape and a confidence out."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from yolo_robot.vocab import Shape

__all__ = ["Point", "Recognition", "Recognizer"]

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

    Implementations never raise on any path: too little motion, degenerate or non-finite
    input gives ``Recognition(Shape.NONE, confidence)``.
    """

    def classify(self, points: Sequence[Point]) -> Recognition: ...
