"""What the tests and the benchmarks share, for your own tests too; nothing the robot runs.

- `CHROMIUM`, `CHROMIUM_ARGS`: how to start Debian's headless chromium for the panel's
  browser tests and benchmarks (Playwright's ``executable_path`` and ``args``). One place
  for the flags: without the background-networking ones chromium keeps trying to reach
  the network, which CI refuses.
- `ProtractorRecognizer`: Protractor (Li 2010), the fast cousin of the $1 recogniser, a
  gesture baseline to compare a shape model with (the shapes benchmark's row (b)). Each
  training trace is a template: resampled to 16 points, centred, scaled to a unit vector;
  the distance to a template is the angle between the vectors at the best rotation (closed
  form). Templates are stored in both directions of travel, so a path drawn backwards
  matches too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from yolo_robot.shapes.base import UNKNOWN, Point, Recognition
from yolo_robot.shapes.features import MIN_EXTENT
from yolo_robot.shapes.geometry import Array, clean, resample
from yolo_robot.vocab import Shape

__all__ = ["CHROMIUM", "CHROMIUM_ARGS", "ProtractorRecognizer"]

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

_N = 16


def _vector(points: Sequence[Point] | Array) -> Array | None:
    p = clean(points)
    if p.shape[0] < 2 or float(np.max(np.ptp(p, axis=0))) < MIN_EXTENT:
        return None
    q = resample(p, _N)
    q = q - q.mean(axis=0)
    v = q.reshape(-1)
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else None


class ProtractorRecognizer:
    """Nearest template by Protractor's rotation-invariant angular distance."""

    def __init__(self) -> None:
        self._t = np.zeros((0, 2 * _N))
        self._y: list[Shape] = []

    def fit(self, traces: Sequence[Array], labels: Sequence[Shape]) -> ProtractorRecognizer:
        """Keep every trace as a template (both directions of travel).

        Args:
            traces: the training paths, one array of (x, y) points each.
            labels: the shape of each trace.
        """
        rows: list[Array] = []
        ys: list[Shape] = []
        for pts, label in zip(traces, labels, strict=True):
            v = _vector(pts)
            if v is None:
                continue
            back = v.reshape(-1, 2)[::-1].reshape(-1)
            rows += [v, back]
            ys += [label, label]
        self._t = np.asarray(rows).reshape(-1, 2 * _N)
        self._y = ys
        return self

    def classify(self, points: Sequence[Point] | Array) -> Recognition:
        """The nearest template's shape; confidence 1 at no angle, 0 at a right angle.

        Args:
            points: the path to recognise.
        """
        v = _vector(points)
        if v is None or not self._y:
            return UNKNOWN
        t = self._t
        a = t[:, 0::2] @ v[0::2] + t[:, 1::2] @ v[1::2]
        b = t[:, 0::2] @ v[1::2] - t[:, 1::2] @ v[0::2]
        cos = np.clip(np.hypot(a, b), -1.0, 1.0)  # a·cosθ + b·sinθ at the best θ
        dist = np.arccos(cos)
        i = int(np.argmin(dist))
        return Recognition(self._y[i], float(1.0 - dist[i] / (math.pi / 2)))
