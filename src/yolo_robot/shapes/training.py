"""Training shape models (needs the ``train`` extra: scikit-learn; never used at run time)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from yolo_robot.shapes.features import FEATURE_NAMES, N_RESAMPLE, path_features, prepare
from yolo_robot.shapes.forest import Forest
from yolo_robot.shapes.geometry import Array, Mask
from yolo_robot.shapes.model import DEFAULT_ROCKET_MARGIN, DEFAULT_THRESHOLD, ForestRecognizer
from yolo_robot.shapes.rocket import CHANNELS, Rocket, RocketHead, channels
from yolo_robot.vocab import Shape

__all__ = ["FOREST_PARAMS", "feature_matrix", "signal_tensor", "train_forest", "train_rocket_head"]

_ORDER = [s.value for s in Shape]

#: Chosen by repeated cross-validation on the development traces (see docs/shapes.md).
FOREST_PARAMS: dict[str, Any] = {
    "n_estimators": 150,
    "max_features": 0.3,
    "min_samples_leaf": 1,
    "max_depth": 10,
}


def feature_matrix(traces: Sequence[Array]) -> tuple[Array, Mask]:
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


def signal_tensor(traces: Sequence[Array]) -> tuple[Array, Mask]:
    """Rocket input signals (N, C, L) of the traces with enough motion, and the kept mask."""
    rows: list[Array] = []
    keep = np.zeros(len(traces), dtype=bool)
    for i, t in enumerate(traces):
        q = prepare(t)
        sig = channels(q) if q is not None else None
        if sig is not None:
            rows.append(sig)
            keep[i] = True
    x = np.asarray(rows, dtype=np.float64).reshape(-1, len(CHANNELS), N_RESAMPLE)
    return x, keep


def train_rocket_head(
    signals: Array, cls_index: Array, n_classes: int, *, seed: int = 0, draws: int = 1
) -> RocketHead:
    """Fit the rocket transform (biases from up to 300 of the signals) and a ridge head.

    ``draws`` > 1 joins that many random kernel draws (seeds ``seed + 1000 k``) into one
    transform under one ridge: less dependence on the luck of one draw, for ``draws``
    times the head's cost (docs/shapes.md, "Trying for 80 %", ``c'-3heads``).
    """
    from sklearn.linear_model import RidgeClassifierCV
    from sklearn.preprocessing import StandardScaler

    rng = np.random.default_rng(seed)
    ref = signals[np.sort(rng.permutation(signals.shape[0])[:300])]
    parts = [Rocket.fit(ref, seed=seed + 1000 * k) for k in range(draws)]
    rocket = (
        parts[0]
        if draws == 1
        else Rocket(
            np.concatenate([r.dilations for r in parts]),
            np.concatenate([r.order for r in parts]),
            np.concatenate([r.bias for r in parts]),
        )
    )
    f = rocket.transform(signals)
    sc = StandardScaler().fit(f)
    ridge = RidgeClassifierCV(alphas=np.logspace(-1, 5, 13)).fit(sc.transform(f), cls_index)
    coef = np.zeros((n_classes, f.shape[1]))
    icpt = np.full(n_classes, -1.0)
    present = ridge.classes_.astype(np.int64)
    w = np.atleast_2d(ridge.coef_)
    b = np.atleast_1d(ridge.intercept_)
    if present.shape[0] == 2:  # binary ridge gives one score: +s for class 1, -s for class 0
        w = np.vstack([-w, w])
        b = np.concatenate([-b, b])
    scale = np.where(sc.scale_ > 0, sc.scale_, 1.0)
    coef[present] = w / scale
    icpt[present] = b - (w / scale) @ sc.mean_
    return RocketHead(rocket, coef.astype(np.float32), icpt.astype(np.float32))


def train_forest(
    traces: Sequence[Array],
    labels: Sequence[Shape],
    *,
    seed: int = 0,
    threshold: float = DEFAULT_THRESHOLD,
    params: dict[str, Any] | None = None,
    info: dict[str, Any] | None = None,
    rocket: bool = False,
    rocket_weight: float = 0.5,
    rocket_margin: float | None = DEFAULT_ROCKET_MARGIN,
    rocket_draws: int = 1,
    features: tuple[Array, Mask] | None = None,
    signals: tuple[Array, Mask] | None = None,
) -> ForestRecognizer:
    """Fit an extra-trees ensemble on the traces' features and export it to numpy.

    With ``rocket``, also fit a `RocketHead` on the same
    traces; the recogniser averages both (``rocket_weight`` for the rocket head), except
    when the head alone is sure by ``rocket_margin`` (``None``: always average).
    ``features`` / ``signals``: the traces' `feature_matrix` / `signal_tensor`
    when already computed (cross-validation reuses them; the result is the same).
    """
    from sklearn.ensemble import ExtraTreesClassifier

    x, keep = features if features is not None else feature_matrix(traces)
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
    head = None
    if rocket:
        sig, skeep = signals if signals is not None else signal_tensor(traces)
        y_sig = np.array([classes.index(v) for v in y_all[skeep]])
        head = train_rocket_head(sig, y_sig, len(classes), seed=seed, draws=rocket_draws)
        meta["rocket"] = {
            "trainer": "sklearn.RidgeClassifierCV",
            "weight": rocket_weight,
            "margin": rocket_margin,
            **({"draws": rocket_draws} if rocket_draws != 1 else {}),
        }
    meta.update(info or {})
    return ForestRecognizer(
        forest,
        [Shape.parse(c) for c in classes],
        threshold=threshold,
        info=meta,
        rocket=head,
        rocket_weight=rocket_weight,
        rocket_margin=rocket_margin if head is not None else None,
    )
