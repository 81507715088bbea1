"""On the real traces, the project's recogniser beats the original and Protractor.

Same folds for everyone; one repeat of 10-fold CV (the benchmark script does more).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest

from yolo_robot.shapes import OriginalRecognizer
from yolo_robot.shapes.datasets import Trace
from yolo_robot.shapes.evaluation import cross_validate, stratified_folds
from yolo_robot.shapes.geometry import Array
from yolo_robot.testing import ProtractorRecognizer
from yolo_robot.vocab import Shape


def test_folds_are_stratified_and_partition() -> None:
    labels = [Shape.SPIKES] * 23 + [Shape.RECT] * 17 + [Shape.LOOPS] * 10
    folds = stratified_folds(labels, 10, np.random.default_rng(0))
    allidx = np.sort(np.concatenate(folds))
    np.testing.assert_array_equal(allidx, np.arange(len(labels)))
    for f in folds:
        assert sum(labels[i] is Shape.LOOPS for i in f) == 1


def test_project_beats_original_and_protractor(dev_traces: list[Trace]) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    from yolo_robot.shapes.training import train_forest

    x = [t.points for t in dev_traces]
    y = [t.label for t in dev_traces]

    def project(tx: Sequence[Array], ty: Sequence[Shape]) -> object:
        return train_forest(tx, ty, seed=0, params={"n_estimators": 60})

    res = cross_validate(
        {
            "original": lambda tx, ty: OriginalRecognizer(k=3).fit(tx, ty),
            "protractor": lambda tx, ty: ProtractorRecognizer().fit(tx, ty),
            "project": project,  # type: ignore[dict-item]
        },
        x,
        y,
        k=10,
        repeats=1,
        seed=1,
    )
    acc = {k: v.mean for k, v in res.items()}
    assert acc["project"] > acc["original"] + 0.15, acc
    assert acc["project"] > acc["protractor"] + 0.1, acc
    assert acc["project"] > 0.7, acc
