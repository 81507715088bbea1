"""Features of a movement path that survive a child's hand.

Two sets:

* `cali_features` — the original's four CALI ratios (spec §9), faithfully: undefined
  (``None``) when the path encloses no area, which is why the original cannot classify a
  straight push.
* `path_features` — this project's set. The path is resampled by arc length (so speed
  changes and hesitations vanish) and every feature is a ratio or a count, so it does not
  depend on where the path starts, its size, its rotation or the direction of travel:
  straightness, closure, aspect ratios, hull ratios, self-crossings, turning-angle
  statistics at several scales, corner and reversal counts, a histogram of stroke
  directions relative to the main axis, and the CALI ratios in log form.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from yolo_robot.shapes.geometry import (
    Array,
    clean,
    convex_hull,
    min_area_rect,
    min_enclosing_circle,
    path_length,
    polygon_area,
    resample,
    self_crossings,
    simplify_scales,
)

__all__ = [
    "FEATURE_GROUPS",
    "FEATURE_NAMES",
    "MIN_EXTENT",
    "N_RESAMPLE",
    "cali_features",
    "features_of_resampled",
    "named_features",
    "path_features",
    "prepare",
]

#: Points after arc-length resampling: enough for 3-4 corners and 3 curls, cheap to process.
N_RESAMPLE = 64

#: Below this extent (sensor counts, under a millimetre of floor) a path is "too little
#: motion"; the smallest real traces span only 16 counts.
MIN_EXTENT = 12.0

#: Features by name, in vector order.
Named = dict[str, float]

_TWO_PI = 2.0 * math.pi
_TURN_BINS = np.array([15.0, 45.0, 90.0, 135.0])


def cali_features(points: Sequence[Sequence[float]] | npt.ArrayLike) -> Array | None:
    """The original's 4 features: P²/A, A_circle/A, P/P_rect, A²/(A_rect·A_circle).

    ``A`` and ``P`` are the area and perimeter of the path closed back to its start (as
    OpenCV's contour functions measure them). ``None`` when the area is 0.
    """
    p = clean(points)
    if p.shape[0] < 3:
        return None
    area = polygon_area(p)
    if not area > 1e-9:
        return None
    per = path_length(p) + float(np.hypot(*(p[-1] - p[0])))
    hull = convex_hull(p)
    rect_area, w, h = min_area_rect(hull)
    radius = min_enclosing_circle(p)
    circ_area = math.pi * radius * radius
    rect_per = 2.0 * (w + h)
    if rect_area <= 0 or circ_area <= 0 or rect_per <= 0:
        return None
    out = np.array(
        [per * per / area, circ_area / area, per / rect_per, area * area / (rect_area * circ_area)]
    )
    return out if bool(np.all(np.isfinite(out))) else None


def prepare(points: Sequence[Sequence[float]] | npt.ArrayLike) -> Array | None:
    """Clean and resample a path; ``None`` when there is too little motion to judge."""
    p = clean(points)
    if p.shape[0] < 3:
        return None
    ext = p.max(axis=0) - p.min(axis=0)
    if float(np.hypot(ext[0], ext[1])) < MIN_EXTENT:
        return None
    q = resample(p, N_RESAMPLE)
    return np.asarray(q - q.mean(axis=0), dtype=np.float64)


def _wrap(a: Array) -> Array:
    return (a + math.pi) % _TWO_PI - math.pi


def _turning(q: Array, w: int) -> Array:
    """Turning angle at each interior point between the chords to ±w points away."""
    a = q[w:-w] - q[: -2 * w]
    b = q[2 * w :] - q[w:-w]
    ang = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.einsum("ij,ij->i", a, b))
    return np.asarray(ang, dtype=np.float64)


def _peaks(a: Array, thr: float) -> Array:
    """Local maxima of ``a`` above ``thr`` (plateaus count once)."""
    if a.shape[0] < 3:
        return np.zeros(0, dtype=np.float64)
    pad = np.concatenate(([-np.inf], a, [-np.inf]))
    m = (pad[1:-1] > pad[:-2]) & (pad[1:-1] >= pad[2:]) & (a > thr)
    return a[m]


def _reversals(s: Array, hyst: float) -> int:
    """Direction changes of a 1-D signal, ignoring wiggles smaller than ``hyst``."""
    count = 0
    direction = 0
    ref = float(s[0])
    for v in s.tolist():
        if direction >= 0 and v < ref - hyst:
            if direction > 0:
                count += 1
            direction, ref = -1, v
        elif direction <= 0 and v > ref + hyst:
            if direction < 0:
                count += 1
            direction, ref = 1, v
        elif (direction > 0 and v > ref) or (direction < 0 and v < ref):
            ref = v
    return count


def _concentration(t: Array) -> float:
    """Share of all turning done at the sharpest eighth of the points (corners vs. bends)."""
    total = float(t.sum())
    if t.size == 0 or total <= 0:
        return 0.0
    k = max(1, t.size // 8)
    return float(np.sort(t)[-k:].sum()) / total


def _sum(values: list[float]) -> float:
    """Sum in numpy's order (sequential below 8 terms): the same bits as the vectorised form."""
    if len(values) < 8:
        total = 0.0
        for v in values:
            total += v
        return total
    return float(np.sum(np.asarray(values)))


#: What `_strokes` measures, in order (``mean_turn`` only for the coarse scale).
_STROKE_NAMES = ("segments", "longest", "second", "right", "sharp", "alternation")


def _strokes(v: Array, prefix: str, *, mean_turn: bool = False) -> Named:
    """The path as a hand's few straight strokes: their number, lengths and corner kinds.

    Right corners (55-125 degrees) mark rects, sharp ones (> 125) spikes, alternating turn
    signs zig-zags and staircases. The simplified path has a handful of vertices, so after
    two vectorised calls the rest is plain Python (numpy's per-call cost dominates there).
    """
    seg = v[1:] - v[:-1]
    seg_len: list[float] = np.hypot(seg[:, 0], seg[:, 1]).tolist()
    lens = sorted(seg_len, reverse=True)
    total = _sum(lens) or 1.0
    n = len(lens)
    right = sharp = alt = mt = 0.0
    if n >= 2:
        ang: list[float] = np.arctan2(seg[:, 1], seg[:, 0]).tolist()
        signs: list[float] = []
        degs: list[float] = []
        for a0, a1 in itertools.pairwise(ang):
            turn = (a1 - a0 + math.pi) % _TWO_PI - math.pi
            a = math.degrees(abs(turn))
            degs.append(a)
            if 55 <= a <= 125:
                right += 1.0
            elif a > 125:
                sharp += 1.0
            if a > 25:
                signs.append(1.0 if turn > 0 else -1.0 if turn < 0 else 0.0)
        if len(signs) > 1:
            changes = sum(1 for s0, s1 in itertools.pairwise(signs) if s0 != s1)
            alt = changes / (len(signs) - 1)
        mt = _sum(degs) / len(degs) / 180.0
    values = [float(n), lens[0] / total, lens[1] / total if n > 1 else 0.0, right, sharp, alt]
    out = {f"{prefix}_{k}": v for k, v in zip(_STROKE_NAMES, values, strict=True)}
    if mean_turn:
        out[f"{prefix}_mean_turn"] = mt
    return out


def _log_ratio(x: float) -> float:
    return math.log1p(min(max(x, 0.0), 1e12))


def _bins(prefix: str, edges: Sequence[float]) -> list[str]:
    """``prefix_0_15``, ``prefix_15_45``…: one name per histogram bin between ``edges``."""
    return [f"{prefix}_{lo:g}_{hi:g}" for lo, hi in itertools.pairwise(edges)]


_TURN_HIST = _bins("turn_hist", [0.0, *_TURN_BINS.tolist(), 180.0])
_DIR_HIST = _bins("dir_hist", [15.0 * k for k in range(7)])


class _Path:
    """What several feature groups measure on one prepared path, computed once."""

    def __init__(self, q: Array, seg: Array, seg_len: Array, length: float) -> None:
        q = q / length  # unit length: every distance below is a fraction of the path
        self.q = q
        self.seg = seg / length
        self.seg_len = seg_len
        self.chord = float(np.hypot(*(q[-1] - q[0])))
        # principal axes of the 2x2 covariance in closed form (numpy's eigh costs more here)
        c = q - q.mean(axis=0)
        sxx = float(np.dot(c[:, 0], c[:, 0]))
        syy = float(np.dot(c[:, 1], c[:, 1]))
        sxy = float(np.dot(c[:, 0], c[:, 1]))
        half = math.hypot((sxx - syy) / 2.0, sxy)
        self.l1 = (sxx + syy) / 2.0 + half
        self.l2 = (sxx + syy) / 2.0 - half
        phi = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
        self.major = np.array([math.cos(phi), math.sin(phi)])
        self.minor = np.array([-self.major[1], self.major[0]])
        self.hull = convex_hull(q)
        self.hull_area = polygon_area(self.hull)
        self.rect_area, self.rw, self.rh = min_area_rect(self.hull)
        radius = min_enclosing_circle(self.hull, is_hull=True)
        self.circ_area = math.pi * radius * radius
        self.diag = math.hypot(self.rw, self.rh)
        self.area = polygon_area(q)
        theta = np.arctan2(self.seg[:, 1], self.seg[:, 0])
        self.tau1 = _wrap(theta[1:] - theta[:-1])
        self.t2 = np.abs(_turning(q, 2))
        self.t4s = _turning(q, 4)
        self.t4 = np.abs(self.t4s)


def _extent(g: _Path) -> Named:
    """How far the path goes, how closed and how elongated it is, how it fills its hull."""
    q, chord, diag, hull = g.q, g.chord, g.diag, g.hull
    if hull.shape[0] > 1:
        he = np.concatenate([hull[1:], hull[:1]]) - hull
        hull_per = float(np.sum(np.hypot(he[:, 0], he[:, 1])))
    else:
        hull_per = 0.0
    rw, rh = g.rw, g.rh
    if chord > 1e-9:
        u = (q[-1] - q[0]) / chord
        dev = np.abs((q[:, 0] - q[0, 0]) * u[1] - (q[:, 1] - q[0, 1]) * u[0])
        max_dev = float(dev.max())
    else:
        max_dev = float(np.max(np.hypot(q[:, 0] - q[0, 0], q[:, 1] - q[0, 1])))
    return {
        "straightness": chord,
        "closure": chord / diag if diag > 0 else 0.0,
        "pca_aspect": math.sqrt(max(g.l2, 0.0) / g.l1) if g.l1 > 0 else 0.0,
        "rect_aspect": min(rw, rh) / max(rw, rh) if max(rw, rh) > 0 else 0.0,
        "hull_over_rect": g.hull_area / g.rect_area if g.rect_area > 0 else 0.0,
        "hull_over_circle": g.hull_area / g.circ_area if g.circ_area > 0 else 0.0,
        "length_over_hull_perimeter": 1.0 / hull_per if hull_per > 0 else 0.0,
        "area_over_hull": g.area / g.hull_area if g.hull_area > 0 else 0.0,
        "max_chord_deviation": max_dev,
        "self_crossings": float(self_crossings(q)),
    }


def _turning_group(g: _Path) -> Named:
    """How much and how consistently the path turns, at the finest and a coarser scale."""
    tau1, t2 = g.tau1, g.t2
    total_turn = float(np.sum(np.abs(tau1))) / _TWO_PI
    net_turn = abs(float(np.sum(tau1))) / _TWO_PI
    cum = np.cumsum(tau1)
    deg = np.degrees(t2)
    hist = np.bincount(np.digitize(deg, _TURN_BINS), minlength=5)[:5] / max(deg.shape[0], 1)
    return {
        "total_turning": total_turn,
        "net_turning": net_turn,
        "turning_consistency": net_turn / total_turn if total_turn > 0 else 0.0,
        "winding_range": (max(float(cum.max()), 0.0) - min(float(cum.min()), 0.0)) / _TWO_PI,
        "max_turn_w2": float(t2.max()) if t2.size else 0.0,
        "mean_abs_turn_w1": float(np.abs(tau1).sum()) / max(tau1.size, 1),
        "straight_fraction": (
            np.count_nonzero(t2 < math.radians(10)) / t2.size if t2.size else 1.0
        ),
        **dict(zip(_TURN_HIST, hist.tolist(), strict=True)),
    }


def _corners(g: _Path) -> Named:
    """Corners (turning peaks) at two scales, sharp and right ones, and curvature flips."""
    c2 = _peaks(g.t2, math.radians(45))
    c4 = _peaks(g.t4, math.radians(45))
    strong = g.t4s[g.t4 > math.radians(20)]
    sign_changes = int(np.count_nonzero(np.diff(np.sign(strong)) != 0)) if strong.size > 1 else 0
    return {
        "corners_w2": float(c2.size),
        "corners_w4": float(c4.size),
        "sharp_corners_w2": float(int(np.count_nonzero(c2 > math.radians(120)))),
        "sharp_corners_w4": float(int(np.count_nonzero(c4 > math.radians(120)))),
        "right_corners_w4": float(
            int(np.count_nonzero((c4 >= math.radians(55)) & (c4 <= math.radians(125))))
        ),
        "curvature_sign_changes": float(sign_changes),
    }


def _reversal_group(g: _Path) -> Named:
    """Back-and-forth along the main axes, with hysteresis of 5 % of the extent."""
    pm = g.q @ g.major
    pn = g.q @ g.minor
    hyst = 0.05 * max(float(pm.max()) - float(pm.min()), 1e-12)
    return {
        "reversals_major": float(_reversals(pm, hyst)),
        "reversals_minor": float(_reversals(pn, hyst)),
    }


def _directions(g: _Path) -> Named:
    """Directions of strokes relative to the main axis, folded to 0-90 degrees."""
    seg = g.seg
    cosang = np.abs(seg @ g.major) / np.maximum(np.hypot(seg[:, 0], seg[:, 1]), 1e-15)
    rel = np.degrees(np.arccos(np.clip(cosang, 0.0, 1.0)))
    dbin = np.minimum((rel / 15.0).astype(np.int64), 5)
    dcount = np.bincount(dbin, weights=g.seg_len, minlength=6)[:6]
    dhist = dcount / max(float(dcount.sum()), 1e-15)
    nz = dhist[dhist > 0]
    return {
        **dict(zip(_DIR_HIST, dhist.tolist(), strict=True)),
        "dir_entropy": float(-np.sum(nz * np.log(nz))),
    }


def _concentration_group(g: _Path) -> Named:
    return {
        "turn_concentration_w2": _concentration(g.t2),
        "turn_concentration_w4": _concentration(g.t4),
    }


def _stroke_group(g: _Path) -> Named:
    """The strokes of the path simplified at a fine and a coarse tolerance."""
    fine, coarse = simplify_scales(g.q, (0.03 * g.diag, 0.08 * g.diag))
    return {**_strokes(fine, "dp_fine"), **_strokes(coarse, "dp_coarse", mean_turn=True)}


def _cali(g: _Path) -> Named:
    """The original's ratios on the resampled path, in log form (they span decades)."""
    per = 1.0 + g.chord
    area, rect_area, circ_area, rw, rh = g.area, g.rect_area, g.circ_area, g.rw, g.rh
    if area > 1e-12 and rect_area > 0 and circ_area > 0:
        values = [
            _log_ratio(per * per / area),
            _log_ratio(circ_area / area),
            _log_ratio(per / (2 * (rw + rh))),
            _log_ratio(area * area / (rect_area * circ_area) * 1e6),
        ]
    else:
        values = [
            _log_ratio(1e12),
            _log_ratio(1e12),
            _log_ratio(per / max(2 * (rw + rh), 1e-12)),
            0.0,
        ]
    names = ("cali_p2_over_a", "cali_circle_over_a", "cali_p_over_rect_p")
    return dict(zip((*names, "cali_a2_over_rect_circle"), values, strict=True))


#: The feature groups, in the order of the vector; each names the values it returns.
FEATURE_GROUPS: tuple[Callable[[_Path], Named], ...] = (
    _extent,
    _turning_group,
    _corners,
    _reversal_group,
    _directions,
    _concentration_group,
    _stroke_group,
    _cali,
)


def named_features(points: Sequence[Sequence[float]] | npt.ArrayLike) -> Named | None:
    """The project's features by name; ``None`` if too little motion."""
    q = prepare(points)
    return None if q is None else _named(q)


def _named(q: Array) -> Named | None:
    seg = q[1:] - q[:-1]
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    length = float(seg_len.sum())
    if not length > 0:
        return None
    g = _Path(q, seg, seg_len, length)
    out: Named = {}
    for group in FEATURE_GROUPS:
        out.update(group(g))
    return out


def _reference_names() -> tuple[str, ...]:
    """The names the groups give, in vector order (taken from a fixed zig-zag)."""
    zigzag = np.array([[float(i), float(i % 2) * 3.0] for i in range(12)]) * 10.0
    named = named_features(zigzag)
    assert named is not None
    return tuple(named)


#: The feature names, in the order of `path_features` (derived from the groups).
FEATURE_NAMES: tuple[str, ...] = _reference_names()


def path_features(points: Sequence[Sequence[float]] | npt.ArrayLike) -> Array | None:
    """The project's feature vector (see `FEATURE_NAMES`); ``None`` if too little motion."""
    q = prepare(points)
    if q is None:
        return None
    return features_of_resampled(q)


def features_of_resampled(q: Array) -> Array | None:
    """Features of an already prepared (resampled, centred) path, as a vector."""
    named = _named(q)
    if named is None:
        return None
    if len(named) != len(FEATURE_NAMES):
        raise AssertionError(
            f"the feature groups gave {len(named)} values, not {len(FEATURE_NAMES)}"
        )
    out = np.fromiter(named.values(), dtype=np.float64, count=len(FEATURE_NAMES))
    if not bool(np.all(np.isfinite(out))):
        out = np.nan_to_num(out, nan=0.0, posinf=1e6, neginf=-1e6)
    return out
