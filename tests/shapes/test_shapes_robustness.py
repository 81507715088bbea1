"""No path makes a recogniser raise, and the answers are still right.

Arbitrary, degenerate, huge and non-finite input. ``classify`` catches nothing but numpy's
FloatingPointError, so a broken model raises here instead of answering ``none``; and every
case with a known answer checks it, on each of the default model's paths: the cascade (the
rocket head answering alone), the blend of both members, and the forest alone.
How long huge paths take is measured by ``benchmarks/shapes_huge_paths.py``, not here.
"""

from __future__ import annotations

import copy
import logging
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from yolo_robot.shapes import OriginalRecognizer, Recognition, load_recognizer, synth
from yolo_robot.shapes.features import cali_features, path_features, prepare
from yolo_robot.shapes.geometry import MAX_POINTS, clean
from yolo_robot.shapes.model import ForestRecognizer
from yolo_robot.shapes.rocket import channels
from yolo_robot.testing import ProtractorRecognizer
from yolo_robot.vocab import Shape

DEFAULT = load_recognizer()
BLEND = DEFAULT.with_rocket_margin(None)
FOREST = copy.copy(DEFAULT)
FOREST.rocket = None
#: The three ways the default model can answer: head alone when sure, blend, forest only.
MEMBERS: dict[str, ForestRecognizer] = {"cascade": DEFAULT, "blend": BLEND, "forest": FOREST}
ORIGINAL = OriginalRecognizer(k=3)
_x, _y = synth.dataset(6, np.random.default_rng(0))
PROTRACTOR = ProtractorRecognizer().fit(_x, _y)
ALL: dict[str, Any] = {**MEMBERS, "original": ORIGINAL, "protractor": PROTRACTOR}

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


def _agrees_with_proba(rec: ForestRecognizer, points: Any) -> None:
    """classify's answer is the best class of proba (or NONE below the threshold)."""
    r = rec.classify(points)
    _check(r)
    p = rec.proba(points)
    if p is None:
        assert r == Recognition(Shape.NONE, 0.0)
        return
    assert p.shape == (len(rec.classes),) and abs(float(p.sum()) - 1.0) < 1e-3  # float16 leaves
    i = int(np.argmax(p))
    assert r.confidence == pytest.approx(float(p[i]))
    assert r.shape is (rec.classes[i] if p[i] >= rec.threshold else Shape.NONE)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(paths)
def test_arbitrary_paths_never_raise(points: list[tuple[float, float]]) -> None:
    for rec in MEMBERS.values():
        _agrees_with_proba(rec, points)
    _check(ORIGINAL.classify(points))
    _check(PROTRACTOR.classify(points))
    f = path_features(points)
    assert f is None or bool(np.all(np.isfinite(f)))
    c = cali_features(points)
    assert c is None or bool(np.all(np.isfinite(c)))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(-5, 5), st.integers(-5, 5)), min_size=0, max_size=40))
def test_tiny_motion_is_none(steps: list[tuple[int, int]]) -> None:
    pts = np.cumsum(np.asarray(steps, dtype=float).reshape(-1, 2), axis=0) * 0.1
    for rec in MEMBERS.values():
        assert rec.classify(pts.tolist()) == Recognition(Shape.NONE, 0.0)


def _circle(n: int, r: float = 500.0) -> list[tuple[float, float]]:
    a = 2 * math.pi / n
    return [(r * math.cos(a * i), r * math.sin(a * i)) for i in range(n)]


NOT_A_PATH = {
    "empty": [],
    "one point": [(3.0, 4.0)],
    "all equal": [(7.0, 7.0)] * 500,
    "huge": [(1e300 * math.cos(i / 9), 1e300 * math.sin(i / 9)) for i in range(100)],
    "nan and inf": [(float("nan"), 1.0), (float("inf"), 2.0), (1.0, float("-inf"))] * 30,
    "not pairs": [(1.0,), (2.0, 3.0, 4.0)],
    "a string": "0,0 100,0 100,100",
    "complex": np.array([[1j * i, 100.0 * i] for i in range(50)]),
}


@pytest.mark.parametrize("name", sorted(NOT_A_PATH))
def test_what_is_not_a_path_is_none_for_every_recogniser(name: str) -> None:
    for rec_name, rec in ALL.items():
        assert rec.classify(NOT_A_PATH[name]) == Recognition(Shape.NONE, 0.0), rec_name


KNOWN = {
    "perfectly straight": ([(float(i * 7), float(i * 3)) for i in range(200)], Shape.STRAIGHT),
    # Only every third row is finite: a jagged line 300 counts long and 6 high.
    "mixed finite and nan": (
        [(float(i), float("nan") if i % 3 else float(i % 7)) for i in range(300)],
        Shape.STRAIGHT,
    ),
    "circle": (_circle(63), Shape.CIRCLE),
    "zigzag": ([(i * 10.0, 100.0 * (i % 2)) for i in range(12)], Shape.SPIKES),
    "three loops along a drift": (
        [(t * 40 - 300 * math.sin(t), -300 * math.cos(t)) for t in np.linspace(0, 6 * math.pi, 99)],
        Shape.LOOPS,
    ),
}


@pytest.mark.parametrize("member", sorted(MEMBERS))
@pytest.mark.parametrize("name", sorted(KNOWN))
def test_known_paths_get_their_shape_on_every_path_of_the_model(name: str, member: str) -> None:
    pts, shape = KNOWN[name]
    r = MEMBERS[member].classify(pts)
    # The forest alone (never the answer at run time: the cascade answers with the head or
    # the blend) is less sure of the 12-point needle zig-zag since the synthetic spikes
    # also hold wide, robot-like zig-zags (issue 11); it still names it.
    floor = 0.35 if (name, member) == ("zigzag", "forest") else 0.45
    assert r.shape is shape and r.confidence > floor, r


UNSURE = "mixed finite and nan"  # the head is not sure of it: the cascade blends


@pytest.mark.parametrize("name", sorted(set(KNOWN) - {UNSURE}))
def test_the_rocket_head_is_sure_of_clear_paths_and_the_cascade_uses_it_alone(name: str) -> None:
    pts, shape = KNOWN[name]
    q = prepare(pts)
    assert q is not None and DEFAULT.rocket is not None and DEFAULT.rocket_margin is not None
    sig = channels(q)
    assert sig is not None
    head = DEFAULT.rocket.proba(sig)
    top = np.sort(head)
    assert DEFAULT.classes[int(np.argmax(head))] is shape
    assert top[-1] - top[-2] >= DEFAULT.rocket_margin, head
    p = DEFAULT.proba(pts)
    assert p is not None
    np.testing.assert_array_equal(p, head)  # the cascade answered with the head alone
    blend = DEFAULT.proba(pts, cascade=False)
    assert blend is not None and not np.array_equal(blend, head)


def test_the_cascade_blends_when_the_head_is_unsure() -> None:
    pts, shape = KNOWN[UNSURE]
    q = prepare(pts)
    assert q is not None and DEFAULT.rocket is not None and DEFAULT.rocket_margin is not None
    sig = channels(q)
    assert sig is not None
    top = np.sort(DEFAULT.rocket.proba(sig))
    assert top[-1] - top[-2] < DEFAULT.rocket_margin
    p, blend = DEFAULT.proba(pts), DEFAULT.proba(pts, cascade=False)
    assert p is not None and blend is not None
    np.testing.assert_array_equal(p, blend)
    assert DEFAULT.classes[int(np.argmax(p))] is shape


def test_the_original_cannot_classify_a_straight_path_the_new_one_can() -> None:
    pts, _ = KNOWN["perfectly straight"]
    assert ORIGINAL.classify(pts) == Recognition(Shape.NONE, 0.0)  # no area: no CALI ratios
    assert DEFAULT.classify(pts).shape is Shape.STRAIGHT


def test_millions_of_points_are_subsampled_and_still_recognised() -> None:
    t = np.linspace(0, 6 * math.pi, 2_000_000)
    pts = np.stack([t * 40 - 300 * np.sin(t), -300 * np.cos(t)], axis=1)
    assert clean(pts).shape[0] <= MAX_POINTS
    for member, rec in MEMBERS.items():
        r = rec.classify(pts)
        assert r.shape is Shape.LOOPS and r.confidence > 0.6, (member, r)
    _check(ORIGINAL.classify(pts))  # type: ignore[arg-type]


class _SpyList(list[tuple[float, float]]):
    """A list that records the slices taken of it (numpy converts a list without them)."""

    def __init__(self, items: list[tuple[float, float]]) -> None:
        super().__init__(items)
        self.slices: list[slice] = []

    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, slice):
            self.slices.append(key)
        return super().__getitem__(key)


def test_a_python_list_of_millions_is_subsampled_before_conversion() -> None:
    pts = _SpyList(_circle(1_000_000))
    r = DEFAULT.classify(pts)
    assert r.shape is Shape.CIRCLE and r.confidence > 0.6, r
    assert pts.slices and all((s.step or 1) > 1 for s in pts.slices), pts.slices
    assert ORIGINAL.classify(pts).shape is Shape.CIRCLE


def test_a_numeric_error_is_logged_and_answered_none(caplog: pytest.LogCaptureFixture) -> None:
    """With numpy set to raise, a path of subnormal coordinates underflows: NONE, logged."""
    pts = [(5e-324 * i, 5e-324 * (i % 3)) for i in range(100)]
    ORIGINAL.classify([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)])  # trained outside errstate
    with caplog.at_level(logging.WARNING, logger="yolo_robot.shapes"), np.errstate(all="raise"):
        assert ORIGINAL.classify(pts) == Recognition(Shape.NONE, 0.0)
    assert "numeric error" in caplog.text


def test_a_bug_in_the_model_is_raised_not_answered_none() -> None:
    class Broken:
        def predict_proba(self, f: Any) -> Any:
            raise IndexError("a bug")

    rec = copy.copy(BLEND)
    rec.forest = Broken()  # type: ignore[assignment]
    with pytest.raises(IndexError, match="a bug"):
        rec.classify(KNOWN["circle"][0])
