"""Plane geometry of movement paths, in plain numpy (no OpenCV on the robot).

Everything here takes float64 arrays of shape (N, 2) that `clean` has already made
finite and bounded; the functions are total on those (no exceptions for N = 0, 1, 2 or
collinear points), which is what lets the recognisers promise never to raise.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

__all__ = [
    "MAX_POINTS",
    "Array",
    "Mask",
    "clean",
    "convex_hull",
    "min_area_rect",
    "min_enclosing_circle",
    "path_length",
    "polygon_area",
    "resample",
    "self_crossings",
    "simplify",
    "simplify_scales",
]

Array = npt.NDArray[np.float64]
#: Which traces of a batch were kept: a boolean mask, the index type numpy accepts.
Mask = npt.NDArray[np.bool_]

#: Paths longer than this are subsampled evenly before anything else: classification time
#: stays bounded for any input (a path of millions of points costs one strided copy).
MAX_POINTS = 2048

log = logging.getLogger(__name__)

_LIMIT = 1e12  # coordinates beyond this are not sensor counts; such paths are rejected


def clean(points: Sequence[Sequence[float]] | npt.ArrayLike) -> Array:
    """Return the path as a finite float64 (N, 2) array, duplicates removed, bounded in size.

    Rows with NaN/inf are dropped (a glitching sensor), huge inputs are subsampled to
    `MAX_POINTS`, and coordinates are shifted to start near 0 so that later sums of
    squares cannot overflow. Anything that is not a list of real number pairs gives an
    empty array (logged at debug level): this is where a bad path's errors are caught.
    """
    if not isinstance(points, np.ndarray) and isinstance(points, Sequence):
        n = len(points)
        if n > 4 * MAX_POINTS:  # subsample before converting: a list of millions is slow
            points = points[:: n // (4 * MAX_POINTS) + 1]
    if isinstance(points, np.ndarray) and np.iscomplexobj(points):
        log.debug("path of complex numbers: treated as no motion")
        return np.zeros((0, 2))
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        log.debug("path is not a list of number pairs (%s): treated as no motion", exc)
        return np.zeros((0, 2))
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0:
        if arr.size:
            log.debug("path of shape %s, not (N, 2): treated as no motion", arr.shape)
        return np.zeros((0, 2))
    if arr.shape[0] > 4 * MAX_POINTS:
        idx = np.linspace(0, arr.shape[0] - 1, 4 * MAX_POINTS).astype(np.int64)
        arr = arr[idx]
    ok = np.abs(arr) < _LIMIT  # False for NaN and inf too
    ok = ok[:, 0] & ok[:, 1]
    if not ok.all():
        arr = arr[ok]
        if arr.shape[0] == 0:
            return np.zeros((0, 2))
    arr = arr - arr[0]
    d = arr[1:] - arr[:-1]
    keep = np.ones(arr.shape[0], dtype=bool)
    keep[1:] = (d[:, 0] != 0.0) | (d[:, 1] != 0.0)
    arr = arr[keep]
    if arr.shape[0] > MAX_POINTS:
        idx = np.linspace(0, arr.shape[0] - 1, MAX_POINTS).astype(np.int64)
        arr = arr[idx]
    return np.ascontiguousarray(arr)


def path_length(p: Array) -> float:
    """Length of the open polyline."""
    if p.shape[0] < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)))


def resample(p: Array, n: int) -> Array:
    """``n`` points equally spaced along the arc length (speed changes of the hand vanish)."""
    if p.shape[0] == 0:
        return np.zeros((n, 2))
    if p.shape[0] == 1:
        return np.repeat(p, n, axis=0)
    d = p[1:] - p[:-1]
    cum = np.empty(p.shape[0])
    cum[0] = 0.0
    np.cumsum(np.hypot(d[:, 0], d[:, 1]), out=cum[1:])
    total = float(cum[-1])
    if total <= 0.0:
        return np.repeat(p[:1], n, axis=0)
    t = np.linspace(0.0, total, n)
    out = np.empty((n, 2))
    out[:, 0] = np.interp(t, cum, p[:, 0])
    out[:, 1] = np.interp(t, cum, p[:, 1])
    return out


def polygon_area(p: Array) -> float:
    """Absolute shoelace area of the path closed back to its start (OpenCV's contourArea)."""
    if p.shape[0] < 3:
        return 0.0
    x, y = p[:, 0], p[:, 1]
    s = float(np.dot(x[:-1], y[1:]) - np.dot(y[:-1], x[1:])) + float(x[-1] * y[0] - y[-1] * x[0])
    return 0.5 * abs(s)


def convex_hull(p: Array) -> Array:
    """Convex hull (Andrew's monotone chain), counter-clockwise, without repeated points."""
    if p.shape[0] < 3:
        return p.copy()
    p = _drop_interior(p)
    pts = p[np.lexsort((p[:, 1], p[:, 0]))]
    d = pts[1:] - pts[:-1]
    keep = np.ones(pts.shape[0], dtype=bool)
    keep[1:] = (d[:, 0] != 0.0) | (d[:, 1] != 0.0)
    pts = pts[keep]
    if pts.shape[0] < 3:
        return pts
    ordered: list[list[float]] = pts.tolist()
    lower: list[list[float]] = []
    upper: list[list[float]] = []
    # plain Python on the point lists, cross products inlined: this is the features' hot spot
    for chain, seq in ((lower, ordered), (upper, ordered[::-1])):
        for pt in seq:
            x, y = pt
            while len(chain) >= 2:
                (ox, oy), (ax, ay) = chain[-2], chain[-1]
                if (ax - ox) * (y - oy) - (ay - oy) * (x - ox) > 0:
                    break
                chain.pop()
            chain.append(pt)
    return np.array(lower[:-1] + upper[:-1], dtype=np.float64)


_OCTAGON = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1]], float)


def _drop_interior(p: Array) -> Array:
    """Akl-Toussaint: points strictly inside the octagon of extremes are not on the hull."""
    if p.shape[0] < 256:  # below this the filter costs more than it saves
        return p
    ext = p[np.argmax(p @ _OCTAGON.T, axis=0)]  # counter-clockwise by direction
    keep = np.ones(ext.shape[0], dtype=bool)
    keep[1:] = np.any(np.diff(ext, axis=0) != 0, axis=1)
    ext = ext[keep]
    if ext.shape[0] > 1 and np.all(ext[-1] == ext[0]):
        ext = ext[:-1]
    if ext.shape[0] < 3:
        return p
    a = ext
    d = np.vstack([ext[1:], ext[:1]]) - ext
    cr = d[None, :, 0] * (p[:, None, 1] - a[None, :, 1]) - d[None, :, 1] * (
        p[:, None, 0] - a[None, :, 0]
    )
    inside = np.all(cr > 0, axis=1)
    return np.asarray(p[~inside], dtype=np.float64)


def min_area_rect(hull: Array) -> tuple[float, float, float]:
    """(area, width, height) of the minimum-area enclosing rectangle (rotating calipers).

    The optimal rectangle has a side on a hull edge, so each edge direction is tried.
    """
    if hull.shape[0] == 0:
        return 0.0, 0.0, 0.0
    if hull.shape[0] < 3:
        d = float(np.hypot(*(hull[-1] - hull[0])))
        return 0.0, d, 0.0
    edges = np.vstack([hull[1:], hull[:1]]) - hull
    norms = np.hypot(edges[:, 0], edges[:, 1])
    ok = norms > 0
    u = edges[ok] / norms[ok, None]
    v = np.stack([-u[:, 1], u[:, 0]], axis=1)
    pu = hull @ u.T
    pv = hull @ v.T
    w = pu.max(axis=0) - pu.min(axis=0)
    h = pv.max(axis=0) - pv.min(axis=0)
    areas = w * h
    i = int(np.argmin(areas))
    return float(areas[i]), float(w[i]), float(h[i])


def _perm(n: int) -> npt.NDArray[np.int64]:
    """A fixed pseudo-random order (Welzl's expected linear time without global state)."""
    return np.argsort((np.arange(n) * 0.6180339887498949) % 1.0, kind="stable")


def _circle2(a: list[float], b: list[float]) -> tuple[float, float, float]:
    cx, cy = (a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0
    return cx, cy, math.hypot(a[0] - cx, a[1] - cy)


def _circle3(a: list[float], b: list[float], c: list[float]) -> tuple[float, float, float] | None:
    ax, ay = a
    bx, by = b
    cx, cy = c
    d = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    if abs(d) < 1e-12:
        return None
    ux = (ax**2 + ay**2) * (by - cy) + (bx**2 + by**2) * (cy - ay) + (cx**2 + cy**2) * (ay - by)
    uy = (ax**2 + ay**2) * (cx - bx) + (bx**2 + by**2) * (ax - cx) + (cx**2 + cy**2) * (bx - ax)
    ux /= d
    uy /= d
    return ux, uy, math.hypot(ax - ux, ay - uy)


def min_enclosing_circle(p: Array, *, is_hull: bool = False) -> float:
    """Radius of the smallest circle holding all points (Welzl, iterative, on the hull).

    Deterministic: the hull order is shuffled with a fixed seed.
    """
    hull = p if is_hull else convex_hull(p)
    n = hull.shape[0]
    if n == 0:
        return 0.0
    if n == 1:
        return 0.0
    pts = hull[_perm(n)].tolist()
    eps = 1e-7

    def inside(c: tuple[float, float, float], q: list[float]) -> bool:
        return math.hypot(q[0] - c[0], q[1] - c[1]) <= c[2] * (1 + eps) + eps

    c = _circle2(pts[0], pts[1])
    for i in range(2, n):
        if inside(c, pts[i]):
            continue
        c = _circle2(pts[0], pts[i])
        for j in range(1, i):
            if inside(c, pts[j]):
                continue
            c = _circle2(pts[i], pts[j])
            for k in range(j):
                if inside(c, pts[k]):
                    continue
                c3 = _circle3(pts[i], pts[j], pts[k])
                if c3 is not None:
                    c = c3
    return c[2]


_TRIU2: dict[int, npt.NDArray[np.bool_]] = {}


def self_crossings(p: Array) -> int:
    """How many times the polyline crosses itself (proper crossings of non-adjacent segments)."""
    n = p.shape[0] - 1
    if n < 3:
        return 0
    a = p[:-1]
    d = p[1:] - a
    # orientation of every point k relative to segment i: cross(d_i, p_k - a_i), computed
    # as before (differences first), once for all points instead of once per segment end
    o = d[:, None, 0] * (p[None, :, 1] - a[:, None, 1]) - d[:, None, 1] * (
        p[None, :, 0] - a[:, None, 0]
    )
    straddle = (o[:, :-1] * o[:, 1:]) < 0  # segment j's ends on both sides of segment i
    upper = _TRIU2.get(n)
    if upper is None:
        upper = np.triu(np.ones((n, n), dtype=bool), k=2)
        if n <= 512:
            _TRIU2[n] = upper
    return int(np.count_nonzero(straddle & straddle.T & upper))


def simplify(p: Array, tol: float) -> Array:
    """Douglas-Peucker simplification: the few strokes a hand meant, without its wobble."""
    return simplify_scales(p, (tol,))[0]


def simplify_scales(p: Array, tols: Sequence[float]) -> list[Array]:
    """Douglas-Peucker at several tolerances for the price of the smallest one.

    The point a segment splits at does not depend on the tolerance, so the recursion for a
    larger tolerance is the top of the one for the smallest: a point survives tolerance
    ``t`` when its own split distance and every ancestor's exceed ``t``. Plain Python on
    lists: for the ~64 points of a resampled path that is several times faster than numpy,
    whose per-call overhead dominates on such small slices.
    """
    n = p.shape[0]
    if n < 3:
        return [p.copy() for _ in tols]
    low = min(tols)
    xs: list[float] = p[:, 0].tolist()
    ys: list[float] = p[:, 1].tolist()
    reach = [0.0] * n  # smallest split distance from the root down to this point
    reach[0] = reach[-1] = math.inf
    stack = [(0, n - 1, math.inf)]
    while stack:
        i, j, up = stack.pop()
        if j <= i + 1:
            continue
        ax, ay = xs[i], ys[i]
        dx, dy = xs[j] - ax, ys[j] - ay
        norm = math.hypot(dx, dy)
        best, arg = -1.0, i + 1
        if norm > 0:
            for m in range(i + 1, j):
                d = abs((xs[m] - ax) * dy - (ys[m] - ay) * dx)
                if d > best:
                    best, arg = d, m
            best /= norm
        else:
            for m in range(i + 1, j):
                d = math.hypot(xs[m] - ax, ys[m] - ay)
                if d > best:
                    best, arg = d, m
        if best > low:
            r = min(best, up)
            reach[arg] = r
            stack.append((i, arg, r))
            stack.append((arg, j, r))
    kept = np.asarray(reach)
    return [np.asarray(p[kept > t], dtype=np.float64) for t in tols]
