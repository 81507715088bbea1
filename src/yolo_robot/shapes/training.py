"""Training shape models (needs the ``train`` extra: scikit-learn; never used at run time)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from yolo_robot.shapes.features import FEATURE_NAMES, path_features
from yolo_robot.shapes.forest import Forest
from yolo_robot.shapes.geometry import Array
from yolo_robot.shapes.model import DEFAULT_THRESHOLD, ForestRecognizer
from yolo_robot.vocab import Shape

__all__ = ["FOREST_PARAMS", "feature_matrix", "train_forest"]

_ORDER = [s.value for s in Shape]

#: Chosen by repeated cross-validation on the development traces (see docs/shapes.md).
FOREST_PARAMS: dict[str, Any] = {
    "n_estimators": 150,
    "max_features": 0.3,
    "min_samples_leaf": 1,
    "max_depth": 10,
}


def feature_matrix(traces: Sequence[Array]) -> tuple[Array, Array]:
    """Feature rows of the traces that have enough motion, and the mask of those kept."""
    rows: list[Array] = []
    keep = np.zeros(len(traces), dtype=bool)
    for i, t in enumerate(traces):
        f = path_features(t)
        if f is not None:
            rows.append(f)
            keep[i] = True
    x = np.asarray(rows, dtype=np.float64).reshape(-1, len(FEATURE_NAMES))
    return x, keep


def train_forest(
    traces: Sequence[Array],
    labels: Sequence[Shape],
    *,
    seed: int = 0,
    threshold: float = DEFAULT_THRESHOLD,
    params: dict[str, Any] | None = None,
    info: dict[str, Any] | None = None,
) -> ForestRecognizer:
    """Fit an extra-trees ensemble on the traces' features and export it to numpy."""
    from sklearn.ensemble import ExtraTreesClassifier

    x, keep = feature_matrix(traces)
    y_all = np.asarray([s.value for s in labels])
    y = y_all[keep]
    if x.shape[0] == 0:
        raise ValueError("no trace with enough motion to learn from")
    classes = sorted(set(y.tolist()), key=_ORDER.index)
    cls_index = np.array([classes.index(v) for v in y])
    p = dict(FOREST_PARAMS)
    p.update(params or {})
    model = ExtraTreesClassifier(random_state=seed, n_jobs=1, **p)
    model.fit(x.astype(np.float32), cls_index)
    forest = Forest.from_sklearn(model)
    meta = {
        "trainer": "sklearn.ExtraTreesClassifier",
        "params": p,
        "seed": seed,
        "n": int(x.shape[0]),
    }
    meta.update(info or {})
    return ForestRecognizer(
        forest, [Shape.parse(c) for c in classes], threshold=threshold, info=meta
    )
