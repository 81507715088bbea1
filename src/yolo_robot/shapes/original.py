"""The original robot's recogniser (spec §9), rebuilt: 4 CALI ratios + k-nearest neighbours.

Kept for two reasons: it is the baseline every claim is measured against, and it is the
"first recogniser" the planner can use before a trained model exists. Unlike the original
it reads its data once, does not crash on bad input, and answers Shape.NONE for a path
without area (the original crashes there). Features are used unscaled, as the original did.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence

import numpy as np

from yolo_robot.shapes.base import UNKNOWN, Point, Recognition
from yolo_robot.shapes.features import cali_features
from yolo_robot.shapes.geometry import Array
from yolo_robot.vocab import Shape

__all__ = ["OriginalRecognizer"]

log = logging.getLogger(__name__)


class OriginalRecognizer:
    """KNN over the original's 4 features. Untrained, it trains itself on synthetic traces.

    ``fit`` takes point arrays and labels; traces without area are skipped (the original
    cannot compute their features either). Ties among the k votes go to the class of the
    nearest neighbour among the tied ones.
    """

    def __init__(self, k: int = 3, *, synthetic_per_class: int = 40, seed: int = 0) -> None:
        self.k = max(1, int(k))
        self._x: Array | None = None
        self._y: list[Shape] = []
        self._synthetic_per_class = synthetic_per_class
        self._seed = seed

    def fit(self, traces: Sequence[Array], labels: Sequence[Shape]) -> OriginalRecognizer:
        rows: list[Array] = []
        ys: list[Shape] = []
        for pts, label in zip(traces, labels, strict=True):
            f = cali_features(pts)
            if f is not None:
                rows.append(f)
                ys.append(label)
        self._x = np.asarray(rows, dtype=np.float64).reshape(-1, 4)
        self._y = ys
        return self

    @property
    def fitted(self) -> bool:
        return self._x is not None

    def _ensure_fitted(self) -> None:
        if self._x is None:
            from yolo_robot.shapes import synth

            traces, labels = synth.dataset(
                self._synthetic_per_class, np.random.default_rng(self._seed)
            )
            self.fit(traces, labels)

    def classify(self, points: Sequence[Point]) -> Recognition:
        """Majority of the k nearest; Shape.NONE for a path without area.

        As for ``ForestRecognizer.classify``: only numpy's FloatingPointError (numpy set to
        raise, an extreme path) is caught and logged; any other exception is a bug.
        """
        self._ensure_fitted()  # training is not the path's doing: its errors are raised
        try:
            return self._classify(points)
        except FloatingPointError as exc:
            log.warning("original recogniser: numeric error on a path (%s): answered none", exc)
            return UNKNOWN

    def _classify(self, points: Sequence[Point]) -> Recognition:
        f = cali_features(points)
        x = self._x
        if f is None or x is None or x.shape[0] == 0:
            return UNKNOWN
        d = np.sum((x - f) ** 2, axis=1)
        k = min(self.k, d.shape[0])
        nearest = np.argsort(d, kind="stable")[:k]
        votes = Counter(self._y[i] for i in nearest)
        top = max(votes.values())
        for i in nearest:  # nearest first: the closest of the tied classes wins
            if votes[self._y[i]] == top:
                return Recognition(self._y[i], top / k)
        return UNKNOWN  # pragma: no cover - unreachable
