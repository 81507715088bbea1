"""Shape recognition: a movement path in sensor counts → the shape a child made with it.

* :func:`load_recognizer` — the recogniser to use (the shipped default model, or a file
  made by ``yolo-robot shapes train``); numpy only at run time.
* :class:`OriginalRecognizer` — the original robot's method (4 CALI ratios + KNN), the
  baseline, and a recogniser that works with no model file at all.
* :mod:`~yolo_robot.shapes.synth` — synthetic child-like traces; :mod:`.datasets` — trace files.
"""

from __future__ import annotations

from yolo_robot.shapes import datasets, synth
from yolo_robot.shapes.base import UNKNOWN, Point, Recognition, Recognizer
from yolo_robot.shapes.model import ForestRecognizer, ModelError, load_recognizer
from yolo_robot.shapes.original import OriginalRecognizer

__all__ = [
    "UNKNOWN",
    "ForestRecognizer",
    "ModelError",
    "OriginalRecognizer",
    "Point",
    "Recognition",
    "Recognizer",
    "datasets",
    "load_recognizer",
    "synth",
]
