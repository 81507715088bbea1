"""Measuring recognisers: stratified cross-validation, accuracy, confusion, latency.

numpy only, so the tests can compare recognisers on the same folds without scikit-learn
deciding the splits.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from yolo_robot.shapes.base import Recognizer
from yolo_robot.shapes.geometry import Array
from yolo_robot.vocab import Shape

__all__ = ["CVResult", "Report", "cross_validate", "evaluate", "stratified_folds"]

Trainer = Callable[[Sequence[Array], Sequence[Shape]], Recognizer]


def stratified_folds(
    labels: Sequence[Shape], k: int, rng: np.random.Generator
) -> list[npt.NDArray[np.int64]]:
    """Test indices of ``k`` folds, each class spread evenly over the folds."""
    folds: list[list[int]] = [[] for _ in range(k)]
    start = 0
    for shape in sorted(set(labels), key=lambda s: s.value):
        idx = [i for i, s in enumerate(labels) if s is shape]
        perm = rng.permutation(len(idx))
        for j, p in enumerate(perm):
            folds[(start + j) % k].append(idx[int(p)])
        start += len(idx)
    return [np.asarray(sorted(f), dtype=np.int64) for f in folds]


@dataclass
class Report:
    """What `evaluate` found on one labelled set."""

    accuracy: float
    classes: list[Shape]
    confusion: npt.NDArray[np.int64]  # rows: true class, columns: predicted (last: NONE)
    latencies_us: list[float] = field(default_factory=list)

    @property
    def median_us(self) -> float:
        return float(np.median(self.latencies_us)) if self.latencies_us else 0.0

    def precision_recall(self) -> dict[str, tuple[float, float]]:
        out: dict[str, tuple[float, float]] = {}
        for i, c in enumerate(self.classes):
            tp = float(self.confusion[i, i])
            pred = float(self.confusion[:, i].sum())
            true = float(self.confusion[i, :].sum())
            out[c.value] = (tp / pred if pred else 0.0, tp / true if true else 0.0)
        return out

    def as_dict(self) -> dict[str, object]:
        return {
            "accuracy": self.accuracy,
            "n": int(self.confusion.sum()),
            "median_us": self.median_us,
            "classes": [c.value for c in self.classes],
            "confusion": self.confusion.tolist(),
            "confusion_columns": [c.value for c in self.classes] + ["none"],
            "precision_recall": {k: list(v) for k, v in self.precision_recall().items()},
        }


def evaluate(recognizer: Recognizer, traces: Sequence[Array], labels: Sequence[Shape]) -> Report:
    """Classify every trace; accuracy counts Shape.NONE answers as wrong."""
    classes = sorted(
        set(labels) | {s for s in Shape.drawable() if s in labels},
        key=lambda s: list(Shape).index(s),
    )
    col = {c: i for i, c in enumerate(classes)}
    conf = np.zeros((len(classes), len(classes) + 1), dtype=np.int64)
    lat: list[float] = []
    right = 0
    for pts, truth in zip(traces, labels, strict=True):
        t0 = time.perf_counter()
        got = recognizer.classify(pts).shape  # type: ignore[arg-type]
        lat.append((time.perf_counter() - t0) * 1e6)
        right += got is truth
        conf[col[truth], col.get(got, len(classes))] += 1
    acc = right / len(labels) if labels else 0.0
    return Report(acc, classes, conf, lat)


@dataclass
class CVResult:
    """Accuracy of each repeat (mean over its folds) and every classification's latency."""

    accuracies: list[float]
    latencies_us: list[float]

    @property
    def mean(self) -> float:
        return float(np.mean(self.accuracies))

    @property
    def std(self) -> float:
        return float(np.std(self.accuracies))

    @property
    def median_us(self) -> float:
        return float(np.median(self.latencies_us)) if self.latencies_us else 0.0

    @property
    def p90_us(self) -> float:
        return float(np.percentile(self.latencies_us, 90)) if self.latencies_us else 0.0


def cross_validate(
    trainers: dict[str, Trainer],
    traces: Sequence[Array],
    labels: Sequence[Shape],
    *,
    k: int = 10,
    repeats: int = 1,
    seed: int = 0,
) -> dict[str, CVResult]:
    """Repeated stratified k-fold CV of several recognisers on exactly the same folds.

    Each trainer gets the training part of a fold only and returns a recogniser; a trainer
    that ignores its input (a fixed model) is evaluated on the same test folds.
    """
    rng = np.random.default_rng(seed)
    out = {name: CVResult([], []) for name in trainers}
    for _ in range(repeats):
        folds = stratified_folds(labels, k, rng)
        right = dict.fromkeys(trainers, 0)
        for test in folds:
            tset = set(test.tolist())
            train = [i for i in range(len(labels)) if i not in tset]
            tr_x = [traces[i] for i in train]
            tr_y = [labels[i] for i in train]
            te_x = [traces[i] for i in test]
            te_y = [labels[i] for i in test]
            for name, make in trainers.items():
                rep = evaluate(make(tr_x, tr_y), te_x, te_y)
                right[name] += round(rep.accuracy * len(te_y))
                out[name].latencies_us.extend(rep.latencies_us)
        for name in trainers:
            out[name].accuracies.append(right[name] / len(labels))
    return out
