"""Plane geometry behind the features: hull and Douglas-Peucker against plain definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from yolo_robot.shapes.geometry import Array, convex_hull, simplify, simplify_scales


def reference_dp(p: Array, tol: float) -> Array:
    """Textbook recursive Douglas-Peucker (first farthest point wins ties)."""
    keep = np.zeros(p.shape[0], dtype=bool)
    keep[0] = keep[-1] = True

    def rec(i: int, j: int) -> None:
        if j <= i + 1:
            return
        a, b = p[i], p[j]
        d = b - a
        norm = math.hypot(d[0], d[1])
        best, arg = -1.0, i + 1
        for m in range(i + 1, j):
            if norm > 0:
                dist = abs((p[m, 0] - a[0]) * d[1] - (p[m, 1] - a[1]) * d[0]) / norm
            else:
                dist = math.hypot(p[m, 0] - a[0], p[m, 1] - a[1])
            if dist > best:
                best, arg = dist, m
        if best > tol:
            keep[arg] = True
            rec(i, arg)
            rec(arg, j)

    rec(0, p.shape[0] - 1)
    return p[keep]


paths = st.integers(3, 80).flatmap(
    lambda n: st.lists(
        st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=n, max_size=n
    )
)


@settings(max_examples=200, deadline=None)
@given(paths, st.lists(st.floats(0.0, 30.0), min_size=1, max_size=4))
def test_simplify_scales_matches_one_run_per_tolerance(
    pts: list[tuple[int, int]], tols: list[float]
) -> None:
    p = np.asarray(pts, dtype=np.float64)
    got = simplify_scales(p, tols)
    for tol, g in zip(tols, got, strict=True):
        want = reference_dp(p, tol)
        assert np.array_equal(g, want), (tol, g, want)
        assert np.array_equal(simplify(p, tol), want)


def test_simplify_keeps_the_corner_of_an_l_and_drops_wobble() -> None:
    xs = np.linspace(0, 100, 21)
    wobble = np.where(np.arange(21) % 2 == 0, 0.0, 1.0)
    leg1 = np.c_[xs, wobble]
    leg2 = np.c_[100 + wobble[1:], xs[1:]]
    p = np.vstack([leg1, leg2])
    fine, coarse = simplify_scales(p, (0.5, 5.0))
    assert coarse.tolist() == [[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]]
    assert fine.shape[0] > coarse.shape[0]


@settings(max_examples=200, deadline=None)
@given(paths)
def test_convex_hull_holds_every_point_and_only_extreme_vertices(
    pts: list[tuple[int, int]],
) -> None:
    p = np.asarray(pts, dtype=np.float64)
    h = convex_hull(p)
    if h.shape[0] < 3:
        # all points on one line: the hull is its two ends (or one point)
        assert h.shape[0] >= 1
        return
    nxt = np.roll(h, -1, axis=0)
    e = nxt - h
    # counter-clockwise and strictly convex: every turn is a left turn
    turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    assert np.all(turn > 0)
    # every input point is inside or on the hull
    cross = e[None, :, 0] * (p[:, None, 1] - h[None, :, 1]) - e[None, :, 1] * (
        p[:, None, 0] - h[None, :, 0]
    )
    assert np.all(cross >= -1e-9)
    # every hull vertex is an input point, none repeated
    assert {tuple(v) for v in h.tolist()} <= {tuple(v) for v in p.tolist()}
    assert len({tuple(v) for v in h.tolist()}) == h.shape[0]


@pytest.mark.parametrize(
    ("pts", "want"),
    [
        ([(0, 0), (4, 0), (4, 3), (0, 3), (2, 1), (1, 2)], [(0, 0), (4, 0), (4, 3), (0, 3)]),
        ([(0, 0), (1, 1), (2, 2), (3, 3)], [(0, 0), (3, 3)]),
    ],
)
def test_convex_hull_of_known_sets(pts: list[tuple[int, int]], want: list[tuple[int, int]]) -> None:
    assert [tuple(v) for v in convex_hull(np.asarray(pts, dtype=np.float64)).tolist()] == [
        (float(x), float(y)) for x, y in want
    ]
