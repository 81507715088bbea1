"""Shape recognition: a movement path in sensor counts → the shape a child made with it.

* `load_recognizer` — the recogniser to use (the shipped default model, or a file
  made by ``yolo-robot shapes train``); numpy only at run time.
* `OriginalRecognizer` — the original robot's method (4 CALI ratios + KNN), the
  baseline, and a recogniser that works with no model file at all.
* `synth` — synthetic child-like traces; `.datasets` — trace files.

Everything that needs numpy is imported on first use, so the planner (which needs only
the ``Recognizer`` contract) starts without it: on a Raspberry Pi Zero 2 numpy alone takes
most of a second to import.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from yolo_robot.shapes.base import UNKNOWN, FixedRecognizer, Point, Recognition, Recognizer

if TYPE_CHECKING:
    from yolo_robot.shapes import datasets, synth
    from yolo_robot.shapes.model import ForestRecognizer, ModelError, load_recognizer
    from yolo_robot.shapes.original import OriginalRecognizer

__all__ = [
    "UNKNOWN",
    "FixedRecognizer",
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

_LAZY = {
    "datasets": ("yolo_robot.shapes.datasets", None),
    "synth": ("yolo_robot.shapes.synth", None),
    "ForestRecognizer": ("yolo_robot.shapes.model", "ForestRecognizer"),
    "ModelError": ("yolo_robot.shapes.model", "ModelError"),
    "load_recognizer": ("yolo_robot.shapes.model", "load_recognizer"),
    "OriginalRecognizer": ("yolo_robot.shapes.original", "OriginalRecognizer"),
}


def __getattr__(name: str) -> Any:
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'yolo_robot.shapes' has no attribute {name!r}") from None
    value = importlib.import_module(module)
    return value if attr is None else getattr(value, attr)
