"""Synthetic movement traces that look like a child pushing the robot (not like the robot).

Each shape is first drawn as an ideal path in the ways children draw it (spec §9: a child's
"rect" is a U, a staircase or an L with a hook, not the robot's square wave; "loops" are 1-3
irregular curls or one big circle; ...), then passed through a model of the hand and the
sensor: rotation and mirror, uneven aspect, partial strokes, low-frequency wobble, speed
changes and hesitations, sensor noise, integer counts and duplicate removal.

All randomness comes from the ``numpy.random.Generator`` passed in, so a seed reproduces a
trace exactly.

* `generate` — one trace, (N, 2) integer-valued sensor counts, 16-460 points.
* `dataset` — a balanced labelled set (sizes spread like the real traces).
* `child_stroke` — positions as a function of time, for the simulated child.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from yolo_robot.shapes.geometry import Array, resample
from yolo_robot.vocab import Shape

__all__ = ["Stroke", "child_stroke", "dataset", "generate", "ideal"]

_Gen = np.random.Generator


# ----------------------------------------------------------------------------- ideal paths
def _poly(vertices: list[tuple[float, float]], rng: _Gen, round_max: float = 0.12) -> Array:
    """A polyline, its corners optionally softened by Chaikin cutting (a hand rounds them)."""
    v = np.asarray(vertices, dtype=np.float64)
    cut = float(rng.uniform(0.0, round_max))
    if cut > 0.01 and v.shape[0] > 2:
        for _ in range(2):
            a, b = v[:-1], v[1:]
            q = a + cut * (b - a)
            r = b - cut * (b - a)
            mid = np.empty((2 * (v.shape[0] - 1), 2))
            mid[0::2], mid[1::2] = q, r
            v = np.vstack([v[:1], mid[1:-1], v[-1:]])
    return v


def _from_curvature(kappa: Array, total: float = 1.0) -> Array:
    """Integrate a curvature profile (per unit length) into a path of length ``total``."""
    n = kappa.shape[0]
    ds = total / n
    heading = np.concatenate(([0.0], np.cumsum(kappa * ds)))
    steps = np.stack([np.cos(heading), np.sin(heading)], axis=1) * ds
    return np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])


def _turns_path(turns_deg: list[float], lengths: list[float], rng: _Gen, round_max: float) -> Array:
    """Polyline from stroke lengths and the turn (degrees) between consecutive strokes."""
    heading = 0.0
    pts = [(0.0, 0.0)]
    for i, length in enumerate(lengths):
        if i > 0:
            heading += math.radians(turns_deg[i - 1])
        x, y = pts[-1]
        pts.append((x + length * math.cos(heading), y + length * math.sin(heading)))
    return _poly(pts, rng, round_max)


def _spikes(rng: _Gen) -> Array:
    """V, N, W and longer zig-zags: straight strokes joined by sharp reversals."""
    n = int(rng.choice([2, 3, 4, 5], p=[0.3, 0.4, 0.25, 0.05]))
    sign = rng.choice([-1, 1])
    # most reverse sharply; some are squarer; some are wide like the robot's own zig-zag
    # (90° turns) or wider (issue 11: a hand's clear zig-zags were answered rect)
    lo, hi = [(115, 172), (95, 125), (60, 100)][int(rng.choice(3, p=[0.6, 0.2, 0.2]))]
    turns = [sign * (-1) ** i * float(rng.uniform(lo, hi)) for i in range(n - 1)]
    lengths = [float(rng.uniform(0.35, 1.0)) for _ in range(n)]
    return _turns_path(turns, lengths, rng, 0.04)


def _curved(rng: _Gen) -> Array:
    kind = rng.choice(4, p=[0.3, 0.3, 0.25, 0.15])
    n = 200
    s = np.linspace(0.0, 1.0, n)
    if kind == 3:  # a bent line: fairly straight ends, one wide bend (many children's arcs)
        turn = math.radians(rng.uniform(35, 150)) * rng.choice([-1, 1])
        c = rng.uniform(0.3, 0.7)
        w = rng.uniform(0.08, 0.25)
        g = np.exp(-0.5 * ((s - c) / w) ** 2)
        return _from_curvature(turn * g / (g.sum() / n) + rng.normal(0, 0.3))
    if kind == 0:  # one arc, curvature possibly ramping
        turn = math.radians(rng.uniform(50, 210))
        ramp = rng.uniform(-0.8, 0.8)
        k = 1.0 + ramp * (s - 0.5) * 2
        k = np.clip(k, 0.1, None)
        kappa = turn * k / k.mean()
        return _from_curvature(kappa)
    if kind == 1:  # an S: two lobes of opposite sign
        t1 = math.radians(rng.uniform(50, 170))
        t2 = math.radians(rng.uniform(50, 170))
        split = rng.uniform(0.35, 0.65)
        kappa = np.where(s < split, t1 / split, -t2 / (1 - split))
        kappa = np.convolve(kappa, np.ones(25) / 25, mode="same")
        return _from_curvature(kappa)
    periods = rng.uniform(1.0, 2.0)  # the robot's own sine wave
    x = np.linspace(0.0, 1.0, n)
    y = rng.uniform(0.1, 0.35) * np.sin(2 * math.pi * periods * x)
    return np.stack([x, y], axis=1)


def _loops(rng: _Gen) -> Array:
    kind = rng.choice(3, p=[0.55, 0.25, 0.2])
    if kind == 0:  # curls along a drift (prolate trochoid), each curl a little different
        loops = int(rng.choice([1, 2, 3], p=[0.3, 0.4, 0.3]))
        t = np.linspace(0.0, 2 * math.pi * (loops + rng.uniform(0.0, 0.6)), 120 * loops + 60)
        drift = rng.uniform(0.15, 0.8)
        radius = 1.0 + 0.25 * np.sin(t / loops * rng.uniform(0.3, 1.0) + rng.uniform(0, 6))
        x = drift * t - radius * np.sin(t)
        y = -radius * np.cos(t) * rng.uniform(0.6, 1.2)
        return np.stack([x, y], axis=1)
    n = 240
    if kind == 1:  # one big circle that overshoots, with a lead-in
        turn = math.radians(rng.uniform(340, 480))
        kappa = np.full(n, turn) * (1 + 0.3 * np.sin(np.linspace(0, rng.uniform(2, 8), n)))
        lead = int(rng.uniform(0, 0.25) * n)
        kappa[:lead] *= 0.1
        return _from_curvature(kappa)
    # irregular curls: lumps of strong curvature on a gently curving base
    kappa = np.full(n, rng.normal(0.0, 1.0))
    for _ in range(int(rng.integers(1, 4))):
        c = rng.uniform(0.15, 0.85)
        w = rng.uniform(0.05, 0.15)
        turn = math.radians(rng.uniform(300, 420)) * rng.choice([-1, 1])
        g = np.exp(-0.5 * ((np.linspace(0, 1, n) - c) / w) ** 2)
        kappa = kappa + turn * g / (g.sum() / n)
    return _from_curvature(kappa)


def _straight(rng: _Gen) -> Array:
    pts: list[tuple[float, float]] = [(0.0, 0.0), (1.0, 0.0)]
    v = _poly(pts, rng, 0.0)
    if rng.random() < 0.4:  # a small hook at one end
        length = rng.uniform(0.04, 0.18)
        ang = math.radians(rng.uniform(30, 160)) * rng.choice([-1, 1])
        hook = np.array([[1.0 + length * math.cos(ang), length * math.sin(ang)]])
        v = np.vstack([v, hook])
        if rng.random() < 0.5:
            v = v[::-1]
    return v


def _rect(rng: _Gen) -> Array:
    # staircases are rarer than U's and L's: a staircase is a 90° zig-zag turned 45°
    kind = rng.choice(5, p=[0.42, 0.12, 0.31, 0.1, 0.05])

    def turn() -> float:
        return float(rng.normal(90, 10))

    if kind == 0:  # U / C bracket
        side = rng.uniform(0.3, 1.2)
        lengths = [side * rng.uniform(0.7, 1.3), 1.0, side * rng.uniform(0.7, 1.3)]
        sign = rng.choice([-1, 1])
        return _turns_path([sign * turn(), sign * turn()], lengths, rng, 0.05)
    if kind == 1:  # staircase
        n = int(rng.integers(3, 5))
        sign = rng.choice([-1, 1])
        turns = [sign * turn() * (1 if i % 2 == 0 else -1) for i in range(n - 1)]
        lengths = [float(rng.uniform(0.4, 1.0)) for _ in range(n)]
        return _turns_path(turns, lengths, rng, 0.05)
    if kind == 2:  # L, often with a hook
        lengths = [1.0, float(rng.uniform(0.4, 1.1))]
        sign = rng.choice([-1, 1])
        turns = [sign * turn()]
        if rng.random() < 0.9:
            lengths.append(float(rng.uniform(0.1, 0.4)))
            turns.append(sign * turn() * rng.choice([-1, 1]))
        return _turns_path(turns, lengths, rng, 0.05)
    if kind == 3:  # a (nearly) closed rectangle
        w, h = 1.0, float(rng.uniform(0.4, 1.0))
        n = int(rng.choice([4, 5]))
        lengths = [w, h, w, h, w * 0.3][:n]
        sign = rng.choice([-1, 1])
        return _turns_path([sign * turn() for _ in range(n - 1)], lengths, rng, 0.05)
    # the robot's square wave (battlements)
    n = int(rng.integers(4, 9))
    pattern = [1, -1, -1, 1]
    sign = rng.choice([-1, 1])
    turns = [sign * pattern[i % 4] * turn() for i in range(n - 1)]
    lengths = [float(rng.uniform(0.5, 1.0)) for _ in range(n)]
    return _turns_path(turns, lengths, rng, 0.05)


def _circle(rng: _Gen) -> Array:
    n = 240
    turn = math.radians(rng.uniform(330, 395))
    a = np.linspace(0.0, turn, n) + rng.uniform(0, 2 * math.pi)
    r = 1.0 + 0.06 * np.sin(a * rng.integers(1, 4) + rng.uniform(0, 6))
    e = rng.uniform(0.7, 1.0)
    return np.stack([r * np.cos(a), e * r * np.sin(a)], axis=1)


def _forward_and_back(rng: _Gen) -> Array:
    reps = int(rng.choice([1, 2, 3], p=[0.6, 0.3, 0.1]))
    verts: list[tuple[float, float]] = [(0.0, 0.0)]
    for _ in range(reps):
        off = rng.normal(0, 0.03)
        verts.append((rng.uniform(0.85, 1.1), off))
        verts.append((rng.uniform(-0.1, 0.15), off + rng.normal(0, 0.04)))
    return _poly(verts, rng, 0.04)


_IDEAL: dict[Shape, Callable[[_Gen], Array]] = {
    Shape.SPIKES: _spikes,
    Shape.CURVED: _curved,
    Shape.LOOPS: _loops,
    Shape.STRAIGHT: _straight,
    Shape.RECT: _rect,
    Shape.CIRCLE: _circle,
    Shape.FORWARD_AND_BACK: _forward_and_back,
}


def ideal(shape: Shape, rng: _Gen) -> Array:
    """The shape as drawn by a steady hand, dense, unit extent, centred at the origin."""
    if shape is Shape.NONE:
        raise ValueError("Shape.NONE has no path to generate")
    p = _IDEAL[shape](rng)
    p = p - (p.max(axis=0) + p.min(axis=0)) / 2.0
    ext = float(np.max(p.max(axis=0) - p.min(axis=0)))
    return np.asarray(p / ext if ext > 0 else p, dtype=np.float64)


# ----------------------------------------------------------------------------- the hand
def _hand(shape: Shape, rng: _Gen, extent: float, variation: float) -> Array:
    """Ideal path → what a child's hand makes of it: dense (M, 2) floats in counts."""
    p = resample(ideal(shape, rng), 600)
    if rng.random() < 0.5:
        p[:, 1] = -p[:, 1]  # mirror
    aspect = math.exp(rng.normal(0.0, 0.15 * variation))
    p = p * np.array([aspect, 1.0 / aspect])
    ang = rng.uniform(0.0, 2 * math.pi)
    c, s = math.cos(ang), math.sin(ang)
    p = p @ np.array([[c, s], [-s, c]])
    if rng.random() < 0.25 * variation:  # partial: the child starts late or stops early
        cut = int(rng.uniform(0.0, 0.1) * p.shape[0])
        p = p[cut:] if rng.random() < 0.5 else p[: p.shape[0] - cut]
    seg = np.diff(p, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    arc = np.concatenate(([0.0], np.cumsum(seg_len)))
    arc = arc / max(arc[-1], 1e-12)
    normal = np.vstack([seg[:1], seg])[:, ::-1] * np.array([-1.0, 1.0])
    normal = normal / np.maximum(np.hypot(normal[:, 0], normal[:, 1]), 1e-12)[:, None]
    wobble = np.zeros(p.shape[0])
    amp = rng.uniform(0.0, 0.012 if shape is Shape.STRAIGHT else 0.02) * variation
    for _ in range(3):
        f = rng.uniform(0.5, 5.0)
        wobble += amp * rng.uniform(0.3, 1.0) * np.sin(2 * math.pi * f * arc + rng.uniform(0, 6.3))
    p = p + normal * wobble[:, None]
    ext = float(np.max(p.max(axis=0) - p.min(axis=0)))
    return np.asarray(p * (extent / max(ext, 1e-12)), dtype=np.float64)


def _speed_profile(rng: _Gen, n: int, variation: float) -> Array:
    """Cumulative progress 0..1 over ``n`` samples: smooth speed changes and hesitations."""
    t = np.linspace(0.0, 1.0, n)
    v = np.ones(n)
    for _ in range(3):
        v *= np.exp(
            0.35 * variation * np.sin(2 * math.pi * rng.uniform(0.3, 3.0) * t + rng.uniform(0, 6.3))
        )
    for _ in range(int(rng.poisson(0.8 * variation))):  # hesitations
        c = rng.uniform(0.05, 0.95)
        w = rng.uniform(0.01, 0.05)
        v *= 1.0 - 0.9 * np.exp(-0.5 * ((t - c) / w) ** 2)
    v = np.clip(v, 0.02, None)
    prog = np.concatenate(([0.0], np.cumsum(v[:-1])))
    return prog / prog[-1] if prog[-1] > 0 else t


def _sample(dense: Array, progress: Array) -> Array:
    seg = np.hypot(*np.diff(dense, axis=0).T)
    arc = np.concatenate(([0.0], np.cumsum(seg)))
    s = progress * arc[-1]
    return np.stack([np.interp(s, arc, dense[:, 0]), np.interp(s, arc, dense[:, 1])], axis=1)


def generate(
    shape: Shape,
    rng: _Gen,
    *,
    size: float = 1.0,
    variation: float = 1.0,
    points: int | None = None,
) -> Array:
    """One synthetic trace of ``shape``: (N, 2) float64 holding integer sensor counts.

    ``size`` 1.0 is an extent of about 1000 counts (the real traces span about 120-3900);
    ``variation`` scales the hand's sloppiness (0 = a steady hand, 1 = a child);
    ``points`` fixes the number of samples before duplicate removal (default: 16-460,
    from the path length and a random sensor step of about 5-25 counts).
    """
    extent = 1000.0 * max(float(size), 1e-3) * math.exp(rng.normal(0.0, 0.1 * variation))
    dense = _hand(shape, rng, extent, variation)
    length = float(np.sum(np.hypot(*np.diff(dense, axis=0).T)))
    if points is None:
        step = rng.uniform(5.0, 25.0)
        n = int(np.clip(round(length / step), 16, 460))
    else:
        n = max(2, int(points))
    xy = _sample(dense, _speed_profile(rng, n, variation))
    noise = rng.uniform(0.3, 2.0) * variation
    xy = xy + rng.normal(0.0, noise, xy.shape)
    if rng.random() < 0.1 * variation and n > 10:  # a sensor glitch
        i = int(rng.integers(1, n - 1))
        xy[i] += rng.normal(0.0, 0.03 * extent, 2)
    xy = np.round(xy - xy[0])
    keep = np.ones(xy.shape[0], dtype=bool)
    keep[1:] = np.any(np.diff(xy, axis=0) != 0, axis=1)
    return np.asarray(xy[keep], dtype=np.float64)


def dataset(
    per_class: int,
    rng: _Gen,
    *,
    shapes: tuple[Shape, ...] | None = None,
    size_range: tuple[float, float] = (0.12, 3.9),
    variation: float = 1.0,
) -> tuple[list[Array], list[Shape]]:
    """A balanced set: ``per_class`` traces of each shape, sizes log-uniform in ``size_range``."""
    kinds = shapes if shapes is not None else Shape.drawable()
    traces: list[Array] = []
    labels: list[Shape] = []
    lo, hi = math.log(size_range[0]), math.log(size_range[1])
    for _ in range(per_class):
        for shape in kinds:
            size = math.exp(rng.uniform(lo, hi))
            traces.append(generate(shape, rng, size=size, variation=variation))
            labels.append(shape)
    return traces, labels


# ----------------------------------------------------------------------------- in time
@dataclass(frozen=True)
class Stroke:
    """A child's drag in time: ``t`` (seconds from its start) and ``xy`` (counts), same length.

    Positions start at (0, 0); the robot's sensor sees their differences.
    """

    t: Array
    xy: Array

    @property
    def seconds(self) -> float:
        return float(self.t[-1]) if self.t.size else 0.0

    def position(self, t: float) -> tuple[float, float]:
        """Where the hand is ``t`` seconds into the stroke (held at the ends)."""
        return (
            float(np.interp(t, self.t, self.xy[:, 0])),
            float(np.interp(t, self.t, self.xy[:, 1])),
        )

    def as_array(self) -> Array:
        """(N, 3) array of t, x, y."""
        return np.column_stack([self.t, self.xy])


def child_stroke(
    shape: Shape, rng: _Gen, *, size: float = 1.0, seconds: float = 3.0, rate: float = 100.0
) -> Stroke:
    """The hand's position over ``seconds`` while drawing ``shape`` (size 1.0 ≈ 1000 counts).

    Sampled at ``rate`` Hz (finer than the 50 Hz control loop, so the simulator can
    interpolate); speed varies and the hand hesitates as a child's does.
    """
    seconds = max(float(seconds), 0.05)
    n = max(2, round(seconds * rate) + 1)
    extent = 1000.0 * max(float(size), 1e-3)
    dense = _hand(shape, rng, extent, 1.0)
    xy = _sample(dense, _speed_profile(rng, n, 1.0))
    xy = xy - xy[0]
    return Stroke(np.linspace(0.0, seconds, n), xy)
