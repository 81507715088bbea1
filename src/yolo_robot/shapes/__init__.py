"""Shape recognition: movement path → shape + confidence."""

from __future__ import annotations

import os

from yolo_robot.shapes.base import UNKNOWN, Point, Recognition, Recognizer

__all__ = ["UNKNOWN", "Point", "Recognition", "Recognizer", "load_recognizer"]


def load_recognizer(path: str | os.PathLike[str] | None = None) -> Recognizer | None:
    """Placeholder until the recogniser lands: no shapes are recognised."""
    return None
