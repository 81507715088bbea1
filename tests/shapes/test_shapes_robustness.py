"""No path makes a recogniser raise: arbitrary, degenerate, huge and non-finite input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from yolo_robot.shapes import OriginalRecognizer, Recognition, load_recognizer
from yolo_robot.shapes.features import cali_features, path_features
from yolo_robot.shapes.protractor import ProtractorRecognizer
from yolo_robot.vocab import Shape

DEFAULT = load_recognizer()
ORIGINAL = OriginalRecognizer(k=3)

coords = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e4, 1e4),
    st.integers(-(2**40), 2**40).map(float),
    st.sampled_from([0.0, 1.0, -1.0, 1e308, -1e308, 5e-324]),
)
paths = st.lists(st.tuples(coords, coords), max_size=300)


def _check(r: Recognition) -> None:
    assert isinstance(r, Recognition)
    assert isinstance(r.shape, Shape)
    assert math.isfinite(r.confidence) and 0.0 <= r.confidence <= 1.0


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(paths)
def test_arbitrary_paths_never_raise(points: list[tuple[float, float]]) -> None:
    _check(DEFAULT.classify(points))
    _check(ORIGINAL.classify(points))
    path_features(points)
    cali_features(points)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(-5, 5), st.integers(-5, 5)), min_size=0, max_size=40))
def test_tiny_motion_is_none(steps: list[tuple[int, int]]) -> None:
    pts = np.cumsum(np.asarray(steps, dtype=float).reshape(-1, 2), axis=0) * 0.1
    assert DEFAULT.classify(pts.tolist()).shape is Shape.NONE


CASES = {
    "empty": [],
    "one point": [(3.0, 4.0)],
    "all equal": [(7.0, 7.0)] * 500,
    "perfectly straight": [(float(i * 7), float(i * 3)) for i in range(200)],
    "huge": [(1e300 * math.cos(i / 9), 1e300 * math.sin(i / 9)) for i in range(100)],
    "nan and inf": [(float("nan"), 1.0), (float("inf"), 2.0), (1.0, float("-inf"))] * 30,
    "mixed finite and nan": [
        (float(i), float("nan") if i % 3 else float(i % 7)) for i in range(300)
    ],
    "not pairs": [(1.0,), (2.0, 3.0, 4.0)],  # type: ignore[list-item]
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_degenerate_paths(name: str) -> None:
    pts = CASES[name]
    for rec in (DEFAULT, ORIGINAL, ProtractorRecognizer().fit([], [])):
        _check(rec.classify(pts))
    if name in ("empty", "one point", "all equal", "nan and inf"):
        assert DEFAULT.classify(pts).shape is Shape.NONE


def test_straight_path_is_classified_by_the_new_recogniser() -> None:
    pts = [(float(i * 7), float(i * 3)) for i in range(200)]
    assert ORIGINAL.classify(pts).shape is Shape.NONE  # the original cannot: no area
    assert DEFAULT.classify(pts).shape is Shape.STRAIGHT


def test_millions_of_points_are_subsampled() -> None:
    t = np.linspace(0, 6 * math.pi, 2_000_000)
    pts = np.stack([t * 40 - 300 * np.sin(t), -300 * np.cos(t)], axis=1)
    _check(DEFAULT.classify(pts))  # type: ignore[arg-type]
    _check(ORIGINAL.classify(pts))  # type: ignore[arg-type]


def test_a_python_list_of_millions_is_subsampled_before_conversion() -> None:
    pts = [(float(i % 5000), float((i // 5000) * 40)) for i in range(1_000_000)]
    _check(DEFAULT.classify(pts))
