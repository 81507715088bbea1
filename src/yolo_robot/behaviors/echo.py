"""The ``echo`` movement: drive on the floor the path the child just made with the robot.

The paper describes MIRROR as "imitating the collected movement patterns"; the original
could only answer with a canned shape tied to the recognised class. ``echo`` takes it
literally: the robot replays the path recorded during the last touch (``StartContext.path``,
in optical-sensor counts), smoothed so that sensor jitter does not make it shake, at the
behaviour's speed and over its duration — so the replay has the child's shape, at the size
the robot's speed gives it.

It is an ordinary movement registered with `register_movement`,
so it works everywhere a movement does: ``Move("echo", 40, "forward", 1, 4.0)`` in Python,
``move = { shape = "echo", speed = 40, seconds = 4.0 }`` in a character file (also in
creativity maps), ``MoveBehaviorEcho(control, ...)`` in original-style scripts. REVERSE
drives the path backwards and ALTERNATING goes there and back, as for any movement. With
no path yet (or a touch without motion) there is nothing to echo and the robot stays still.

How the path becomes wheel commands: a movement drives each of its direction vectors for
the same time. The smoothed path is cut into ``SEGMENTS`` pieces of equal length, and each
piece gets a number of the ``STEPS`` vectors in proportion to the time it needs — its length
divided by how fast the three omni wheels move the robot in that direction (the wheel
mixing is not equally fast in all directions). Rounding is done on the cumulative count,
so the position error never grows beyond one step.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from functools import lru_cache

from yolo_robot.behaviors.base import StartContext
from yolo_robot.behaviors.motion import MOVEMENTS, register_movement
from yolo_robot.kinematics import body_velocity, wheel_command

__all__ = [
    "MIN_COUNTS",
    "SEGMENTS",
    "SMOOTHING",
    "STEPS",
    "echo_path",
    "shape_distance",
    "smooth_path",
    "travel_distance",
]

#: Equal-length pieces the smoothed path is cut into.
SEGMENTS = 60
#: Direction vectors per repetition (the time resolution of the replay).
STEPS = 240
#: Half-width of the moving average, in fine resampled points (there are 4 per segment), so
#: about 1.7 % of the path's length either side: removes jitter, keeps the corners visible.
SMOOTHING = 4
#: A path shorter than this (sensor counts) is no movement: nothing to echo.
MIN_COUNTS = 20.0

Vector = tuple[float, float]


def _resample(pts: Sequence[Vector], n: int) -> list[Vector]:
    """``n`` points equally spaced along the polyline ``pts`` (ends included)."""
    cum = [0.0]
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        cum.append(cum[-1] + math.hypot(x1 - x0, y1 - y0))
    total = cum[-1]
    out: list[Vector] = []
    j = 0
    for k in range(n):
        s = total * k / (n - 1)
        while j < len(cum) - 2 and cum[j + 1] < s:
            j += 1
        seg = cum[j + 1] - cum[j]
        f = (s - cum[j]) / seg if seg > 0 else 0.0
        (x0, y0), (x1, y1) = pts[j], pts[j + 1]
        out.append((x0 + (x1 - x0) * f, y0 + (y1 - y0) * f))
    return out


def smooth_path(path: Sequence[Vector]) -> list[Vector]:
    """The recorded path, resampled evenly and smoothed; empty when it is no movement.

    Args:
        path: the child's recorded path, (x, y) points in the floor plane.
    """
    pts: list[Vector] = []
    for x, y in path:
        p = (float(x), float(y))
        if not (math.isfinite(p[0]) and math.isfinite(p[1])):
            continue
        if not pts or p != pts[-1]:
            pts.append(p)
    if len(pts) < 2:
        return []
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(pts))
    if length < MIN_COUNTS:
        return []
    fine = _resample(pts, 4 * SEGMENTS + 1)
    smoothed: list[Vector] = []
    last = len(fine) - 1
    for i in range(len(fine)):
        h = min(SMOOTHING, i, last - i)  # the window shrinks at the ends: they stay put
        window = fine[i - h : i + h + 1]
        smoothed.append(
            (sum(p[0] for p in window) / len(window), sum(p[1] for p in window) / len(window))
        )
    return smoothed


def _speed_factor(x: float, y: float) -> float:
    """How fast the robot moves in direction (x, y) at a given duty (relative)."""
    vx, vy, _ = body_velocity(wheel_command(x, y, 100.0), 1.0)
    return math.hypot(vx, vy)


@lru_cache(maxsize=16)
def _echo_vectors(path: tuple[Vector, ...]) -> tuple[Vector, ...]:
    smoothed = smooth_path(path)
    if not smoothed:
        return ()
    pieces = _resample(smoothed, SEGMENTS + 1)
    segments: list[tuple[Vector, float]] = []
    for (x0, y0), (x1, y1) in itertools.pairwise(pieces):
        dx, dy = x1 - x0, y1 - y0
        n = math.hypot(dx, dy)
        if n <= 1e-12:
            continue
        segments.append(((dx / n, dy / n), n / _speed_factor(dx, dy)))
    total = sum(t for _, t in segments)
    if total <= 0:
        return ()
    vectors: list[Vector] = []
    acc = 0.0
    done = 0
    for direction, t in segments:
        acc += t
        upto = round(acc / total * STEPS)
        vectors.extend([direction] * (upto - done))
        done = upto
    return tuple(vectors)


def _unit_size(pts: Sequence[Vector], n: int) -> list[Vector]:
    dedup = [p for i, p in enumerate(pts) if i == 0 or p != pts[i - 1]]
    r = _resample(dedup, n) if len(dedup) >= 2 else list(dedup)
    xs, ys = [p[0] for p in r], [p[1] for p in r]
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    diag = math.hypot(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    return [((x - cx) / diag, (y - cy) / diag) for x, y in r]


def shape_distance(
    recorded: Sequence[Vector], driven: Sequence[Vector], samples: int = 200
) -> tuple[float, float]:
    """How far a driven path is from the recorded one, up to position and size.

    Both are resampled evenly, centred on their bounding boxes and divided by the boxes'
    diagonals; the result is (largest, mean) distance between the two curves (the
    symmetric Hausdorff distance and the mean nearest-point distance) as a fraction of the
    figure's size. This is how the echo's fidelity is measured and stated.

    Args:
        recorded: the child's path.
        driven: the robot's path.
        samples: how many evenly spaced points each path is resampled to.
    """
    if len(recorded) < 2 or len(driven) < 2:
        return (math.inf, math.inf)
    a, b = _unit_size(recorded, samples), _unit_size(driven, samples)
    da = [min(math.dist(p, q) for q in b) for p in a]
    db = [min(math.dist(p, q) for q in a) for p in b]
    return max(*da, *db), (sum(da) + sum(db)) / (len(da) + len(db))


def travel_distance(
    recorded: Sequence[Vector], driven: Sequence[Vector], samples: int = 200
) -> float:
    """Like `shape_distance`, but along the way: the direction of travel counts.

    Both paths are resampled evenly and brought to the same position and size, then the
    k-th point of one is compared with the k-th point of the other; the result is the
    mean of those distances as a fraction of the figure's size. The same figure driven
    backwards (or from another starting point) is far off here, though its
    `shape_distance` is 0.

    Args:
        recorded: the child's path.
        driven: the robot's path.
        samples: how many evenly spaced points each path is resampled to.
    """
    if len(recorded) < 2 or len(driven) < 2:
        return math.inf
    a, b = _unit_size(recorded, samples), _unit_size(driven, samples)
    return sum(math.dist(p, q) for p, q in zip(a, b, strict=True)) / samples


def echo_path(ctx: StartContext) -> Sequence[Vector]:
    """The direction vectors of one repetition of ``echo`` for the path in ``ctx``.

    Args:
        ctx: the start context holding the child's path.
    """
    return _echo_vectors(tuple((float(x), float(y)) for x, y in ctx.path))


if "echo" not in MOVEMENTS:
    register_movement("echo", echo_path)
