"""The synthetic child: realistic ranges, every shape, reproducible from a seed."""

from __future__ import annotations

import numpy as np
import pytest

from yolo_robot.shapes import synth
from yolo_robot.vocab import Shape


@pytest.mark.parametrize("shape", Shape.drawable())
def test_traces_look_like_sensor_counts(shape: Shape) -> None:
    rng = np.random.default_rng(11)
    for _ in range(20):
        p = synth.generate(shape, rng, size=float(rng.uniform(0.12, 3.9)))
        assert p.ndim == 2 and p.shape[1] == 2
        assert 10 <= p.shape[0] <= 460
        assert np.all(np.isfinite(p)) and np.all(p == np.round(p))
        assert np.all(np.any(np.diff(p, axis=0) != 0, axis=1))  # no consecutive duplicates
        assert 60 <= float(np.ptp(p, axis=0).max()) <= 6000


def test_same_seed_same_trace_and_different_seed_different() -> None:
    for shape in Shape.drawable():
        a = synth.generate(shape, np.random.default_rng(5))
        b = synth.generate(shape, np.random.default_rng(5))
        c = synth.generate(shape, np.random.default_rng(6))
        np.testing.assert_array_equal(a, b)
        assert a.shape != c.shape or not np.array_equal(a, c)
    x1, y1 = synth.dataset(3, np.random.default_rng(9))
    x2, y2 = synth.dataset(3, np.random.default_rng(9))
    assert y1 == y2 and len(y1) == 3 * len(Shape.drawable())
    assert all(np.array_equal(a, b) for a, b in zip(x1, x2, strict=True))


def test_size_scales_the_extent() -> None:
    rng = np.random.default_rng(3)
    small = np.median(
        [np.ptp(synth.generate(Shape.RECT, rng, size=0.2), 0).max() for _ in range(10)]
    )
    big = np.median([np.ptp(synth.generate(Shape.RECT, rng, size=2.0), 0).max() for _ in range(10)])
    assert 120 < small < 300 and 1500 < big < 2600


def test_none_has_no_path() -> None:
    with pytest.raises(ValueError):
        synth.generate(Shape.NONE, np.random.default_rng(0))


@pytest.mark.parametrize("shape", Shape.drawable())
def test_child_stroke_in_time(shape: Shape) -> None:
    s = synth.child_stroke(shape, np.random.default_rng(4), size=1.0, seconds=3.0)
    arr = s.as_array()
    assert arr.shape[1] == 3 and arr.shape[0] >= 150
    assert arr[0, 0] == 0.0 and arr[-1, 0] == pytest.approx(3.0)
    assert np.all(np.diff(s.t) > 0)
    assert s.position(0.0) == (0.0, 0.0)
    assert s.position(99.0) == pytest.approx(tuple(s.xy[-1]))
    assert 700 < float(np.ptp(s.xy, axis=0).max()) < 1300
    again = synth.child_stroke(shape, np.random.default_rng(4), size=1.0, seconds=3.0)
    np.testing.assert_array_equal(s.xy, again.xy)
