"""The raw movement a log keeps (``path`` events), read back as points and times.

A touch's ``path`` event (``source: "touch"``) holds the optical sensor's per-tick counts
(``dx``, ``dy``) and their times in whole milliseconds, delta-encoded (``dt``: the first
from ``t0``, the touch's start, then from the previous sample). Summed, they are the
positions the planner classified; a ``shape`` event's window is the slice between its
``window_start`` and its time (the position reached at the window's start first, as the
planner keeps it). A behaviour's ``path`` event (``source: "drive"``) holds the wheel
commands (signed duty, per mille) from ``t0`` until the event's time; ``driven_points``
turns them into the floor path the kinematics give.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from yolo_robot.events import EventType, Key

__all__ = [
    "DrivePath",
    "ShapeWindow",
    "TouchPath",
    "drive_paths",
    "driven_points",
    "shape_windows",
    "touch_paths",
]


@dataclass(frozen=True)
class TouchPath:
    """One touch's movement: positions (sensor counts) and their session times."""

    start: float
    end: float
    times: tuple[float, ...]  # of each position, the first being the touch's start
    points: tuple[tuple[float, float], ...]
    complete: bool = True
    seq: int | None = None

    def window(self, since: float, until: float) -> list[tuple[float, float]]:
        """The planner's window ``(since, until]``, led by the position reached at ``since``."""
        eps = 1e-6
        first = self.points[0]
        out: list[tuple[float, float]] = []
        for t, p in zip(self.times, self.points, strict=True):
            if t <= since + eps:
                first = p
            elif t <= until + eps:
                out.append(p)
        return [first, *out]


@dataclass(frozen=True)
class ShapeWindow:
    """A shape the session recognised, with the points it was recognised from."""

    t: float
    shape: str
    confidence: float | None
    window: str
    points: list[tuple[float, float]]
    touch: TouchPath


@dataclass(frozen=True)
class DrivePath:
    """The wheel commands of one behaviour: change times and signed duties (0–1)."""

    behavior_id: Any
    start: float
    end: float
    times: tuple[float, ...]
    duties: tuple[tuple[float, float, float], ...]


def _times(t0: float, dt: Sequence[Any]) -> list[float]:
    ms0 = round(t0 * 1000)
    return [(ms0 + s) / 1000 for s in itertools.accumulate(int(d) for d in dt)]


def _touch(r: dict[str, Any]) -> TouchPath:
    t0 = float(r.get("t0", r.get("t", 0.0)))
    dt, dx, dy = r.get("dt") or [], r.get("dx") or [], r.get("dy") or []
    if not len(dt) == len(dx) == len(dy):
        raise ValueError(f"path event {r.get('seq')}: dt, dx and dy differ in length")
    xs = itertools.accumulate((int(v) for v in dx), initial=0)
    ys = itertools.accumulate((int(v) for v in dy), initial=0)
    points = tuple((float(x), float(y)) for x, y in zip(xs, ys, strict=True))
    times = (t0, *_times(t0, dt))
    return TouchPath(
        t0,
        float(r.get("t", times[-1])),
        times,
        points,
        bool(r.get("complete", True)),
        r.get("seq") if isinstance(r.get("seq"), int) else None,
    )


def touch_paths(records: Iterable[dict[str, Any]]) -> list[TouchPath]:
    """Every touch's path, in log order (an empty list for logs made before paths)."""
    return [
        _touch(r) for r in records if r.get("type") == EventType.PATH and r.get("source") == "touch"
    ]


def shape_windows(records: Sequence[dict[str, Any]]) -> list[ShapeWindow]:
    """Each logged shape with the window of points it was recognised from.

    A shape is matched to the touch whose time span holds it; the window runs from its
    ``window_start`` (or ``start`` where a log gives that) to its time (or ``end``).
    """
    touches = touch_paths(records)
    out: list[ShapeWindow] = []
    for r in records:
        if r.get("type") != EventType.SHAPE:
            continue
        t = float(r.get("window_end", r.get("end", r.get("t", 0.0))))
        since = r.get("start", r.get("window_start"))
        touch = next((p for p in touches if p.start - 1e-6 <= t <= p.end + 1e-6), None)
        if touch is None:
            continue
        start = float(since) if isinstance(since, int | float) else touch.start
        conf = r.get(Key.CONFIDENCE)
        out.append(
            ShapeWindow(
                t,
                str(r.get("shape")),
                float(conf) if isinstance(conf, int | float) else None,
                str(r.get("window") or ""),
                touch.window(start, t),
                touch,
            )
        )
    return out


def drive_paths(records: Iterable[dict[str, Any]]) -> list[DrivePath]:
    """Every behaviour's wheel commands, in log order."""
    out = []
    for r in records:
        if r.get("type") != EventType.PATH or r.get("source") != "drive":
            continue
        t0 = float(r.get("t0", 0.0))
        wheels = [tuple(int(v) / 1000 for v in w) for w in r.get("wheels") or []]
        out.append(
            DrivePath(
                r.get("behavior_id"),
                t0,
                float(r.get("t", t0)),
                tuple(_times(t0, r.get("dt") or [])),
                tuple((w[0], w[1], w[2]) for w in wheels),
            )
        )
    return out


def driven_points(path: DrivePath, wheel_speed: float = 1.0) -> list[tuple[float, float, float]]:
    """(t, x, y) of the robot on the floor, integrating the wheel commands (kinematics);
    units: ``wheel_speed`` per second at full duty."""
    from yolo_robot.kinematics import WheelCommand, body_velocity

    x = y = 0.0
    out = [(path.start, 0.0, 0.0)]
    ends = [*path.times[1:], path.end]
    for t, end, duty in zip(path.times, ends, path.duties, strict=True):
        cmd = WheelCommand(tuple(abs(d) for d in duty), tuple(d > 0 for d in duty))  # type: ignore[arg-type]
        vx, vy, _ = body_velocity(cmd, wheel_speed)
        x, y = x + vx * (end - t), y + vy * (end - t)
        out.append((round(end, 6), x, y))
    return out
