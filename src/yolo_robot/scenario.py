"""Scenarios: what a simulated child does, read from TOML and played on the simulated body.

A scenario is a list of actions at times (seconds from the session start): ``hold``,
``drag`` (move the robot along a shape or given points while holding it) and ``release``.
Every problem in a file is reported with its place, and a scenario that would make the
child do something impossible (drag a robot nobody holds) is refused before anything runs.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yolo_robot.behaviors.motion import MOVEMENTS
from yolo_robot.body.sim import ChildAction, Stroke
from yolo_robot.checks import (
    Invalid,
    Problems,
    escape,
    list_of,
    number,
    one_of,
    parse_toml,
    path_exists,
    read_text,
    show,
    text,
)
from yolo_robot.errors import ScenarioError
from yolo_robot.vocab import Shape, shape_name_problem

__all__ = [
    "Scenario",
    "ScenarioAction",
    "find_scenario",
    "list_scenarios",
    "load_scenario",
    "parse_scenario",
    "scenario_from_text",
]

#: Sample rate of a generated stroke (positions per second).
STROKE_RATE = 100.0
#: Extent of a drag of size 1.0, in optical-sensor counts.
STROKE_COUNTS = 1000.0
_DO = ("hold", "drag", "release")
#: A hold and the release next to it must be this far apart (more than a control tick).
MIN_GAP = 0.05


@dataclass(frozen=True)
class ScenarioAction:
    at: float
    do: str
    shape: Shape | None = None
    points: tuple[tuple[float, float], ...] = ()
    seconds: float = 3.0
    size: float = 1.0


@dataclass(frozen=True)
class Scenario:
    """A simulated child's script.

    Args:
        actions: what the child does, in time order (hold, drag, release).
        name: its name (the session header's ``scenario``).
        description: one line about it.
        source: the file it was read from, if any.
        text: the TOML text it was read from ("" when built in code): the session header keeps it,
            so a simulated session can be re-run from its log alone.
    """

    actions: tuple[ScenarioAction, ...]
    name: str = "scenario"
    description: str = ""
    source: str = ""
    text: str = ""

    @property
    def last_time(self) -> float:
        return max(
            (a.at + (a.seconds if a.do == "drag" else 0.0) for a in self.actions), default=0.0
        )

    def child_actions(self, rng: random.Random) -> list[ChildAction]:
        """The actions with their strokes made (shape strokes vary with ``rng``).

        Args:
            rng: the random draws of the strokes (seeded: the same story).
        """
        out: list[ChildAction] = []
        for a in self.actions:
            if a.do == "drag":
                out.append(ChildAction(a.at, "stroke", make_stroke(a, rng)))
            else:
                out.append(ChildAction(a.at, a.do))
        return out


def _robot_path(shape: Shape, repetitions: int) -> list[tuple[float, float]]:
    """The robot's own movement of a shape as a polyline of unit steps."""
    from yolo_robot.behaviors import StartContext

    vectors = list(MOVEMENTS[shape.value](StartContext())) * repetitions
    pts = [(0.0, 0.0)]
    for vx, vy in vectors:
        n = math.hypot(vx, vy) or 1.0
        x, y = pts[-1]
        pts.append((x + vx / n, y + vy / n))
    return pts


def _resample(pts: Sequence[tuple[float, float]], seconds: float) -> Stroke:
    """A stroke along ``pts`` at constant speed over ``seconds``."""
    lengths = [0.0]
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        lengths.append(lengths[-1] + math.hypot(x1 - x0, y1 - y0))
    total = lengths[-1]
    n = max(2, int(seconds * STROKE_RATE) + 1)
    times, points = [], []
    j = 0
    for k in range(n):
        s = total * k / (n - 1)
        while j < len(lengths) - 2 and lengths[j + 1] < s:
            j += 1
        seg = lengths[j + 1] - lengths[j] if len(lengths) > 1 else 0.0
        f = (s - lengths[j]) / seg if seg > 0 else 0.0
        (x0, y0) = pts[j]
        (x1, y1) = pts[min(j + 1, len(pts) - 1)]
        times.append(seconds * k / (n - 1))
        points.append((x0 + (x1 - x0) * f, y0 + (y1 - y0) * f))
    return Stroke(times, points)


def make_stroke(a: ScenarioAction, rng: random.Random) -> Stroke:
    """The hand movement of a drag: given points, or a child's version of a shape."""
    if a.points:
        return _resample(
            [(0.0, 0.0), *a.points] if a.points[0] != (0.0, 0.0) else a.points, a.seconds
        )
    assert a.shape is not None
    pts = _child_shape(a.shape, rng)
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    extent = max(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    k = STROKE_COUNTS * a.size / extent
    angle = rng.uniform(-math.pi, math.pi)
    c, s = math.cos(angle), math.sin(angle)
    scaled = [((x * c - y * s) * k, (x * s + y * c) * k) for x, y in pts]
    return _resample(scaled, a.seconds)


def _child_shape(shape: Shape, rng: random.Random) -> list[tuple[float, float]]:
    try:
        import numpy as np

        from yolo_robot.shapes import synth  # type: ignore[attr-defined,unused-ignore]

        gen = np.random.default_rng(rng.getrandbits(63))
        arr = synth.generate(shape, gen)
        return [(float(x), float(y)) for x, y in arr]
    except (ImportError, AttributeError):
        reps = 1 if shape in (Shape.CIRCLE, Shape.STRAIGHT) else 2
        return _robot_path(shape, reps)


# -- parsing --------------------------------------------------------------------------------
_AT = number(0, 86400, what="a time in seconds")
_SECONDS = number(0, 600, low_open=True, what="a duration in seconds")
_SIZE = number(0, 20, low_open=True, what="a size")
_COORD = number(-1e7, 1e7, what="a sensor count")
_POINTS = list_of(
    list_of(_COORD, length=2, what="an [x, y] pair"),
    min_length=2,
    max_length=100_000,
    what="a list of [x, y] pairs",
)
_ALLOWED = ("at", "do", "shape", "points", "seconds", "size")


def _drawable(v: object) -> Shape:
    names = [s.value for s in Shape.drawable()]
    try:
        shape = Shape.parse(v)
    except ValueError:
        raise Invalid(shape_name_problem(v, names)) from None
    if shape is Shape.NONE:
        raise Invalid(shape_name_problem(v, names))
    return shape


def parse_scenario(data: Mapping[str, Any], source: str = "<scenario>") -> Scenario:
    """Build and validate a scenario from parsed TOML; raise listing every problem."""
    pr = Problems()
    pr.check_keys(data, ("name", "description", "actions"), "")
    raw = data.get("actions")
    if not isinstance(raw, list) or not raw:
        pr.add("actions", "missing or empty (need an array of [[actions]] tables)")
        pr.raise_for(ScenarioError, source)
        raise AssertionError  # unreachable: raise_for raised
    name = pr.get(data, "name", "", text(200), Path(source).stem)
    description = pr.get(data, "description", "", text(10_000), "")
    actions: list[ScenarioAction] = []
    for i, item in enumerate(raw):
        path = f"actions[{i}]"
        if not isinstance(item, Mapping):
            pr.add(path, f"expected a table, got {show(item)}")
            continue
        before = len(pr)
        pr.check_keys(item, _ALLOWED, path)
        if "at" not in item:
            pr.add(f"{path}.at", "missing (required)")
        at = pr.get(item, "at", path, _AT, 0.0)
        do = pr.get(item, "do", path, one_of(_DO, normalise=str), "")
        if "do" not in item:
            pr.add(f"{path}.do", f"missing (one of {', '.join(_DO)})")
        shape: Shape | None = None
        points: tuple[tuple[float, float], ...] = ()
        seconds, size = 3.0, 1.0
        if do == "drag":
            if ("shape" in item) == ("points" in item):
                pr.add(path, "a drag needs exactly one of shape or points")
            shape = pr.get(item, "shape", path, _drawable, None)
            pts: list[list[float]] = pr.get(item, "points", path, _POINTS, [])
            points = tuple((p[0], p[1]) for p in pts)
            seconds = pr.get(item, "seconds", path, _SECONDS, 3.0)
            size = pr.get(item, "size", path, _SIZE, 1.0)
        elif do:
            for key in ("shape", "points", "seconds", "size"):
                if key in item:
                    pr.add(f"{path}.{key}", f"only a drag takes {key}")
        if len(pr) == before:
            actions.append(ScenarioAction(at, do, shape, points, seconds, size))
    if not pr:
        for problem in _check_order(actions):
            pr.items.append(problem)
    pr.raise_for(ScenarioError, source)
    return Scenario(tuple(actions), name=name, description=description, source=source)


def _check_order(actions: Sequence[ScenarioAction]) -> list[str]:
    problems = []
    held = False
    drag_until = -1.0
    last = -1.0
    last_edge = -MIN_GAP
    for i, a in enumerate(actions):
        path = f"actions[{i}]"
        if a.at < last:
            problems.append(f"{path}.at: {a.at:g} s comes before the previous action ({last:g} s)")
        last = a.at
        if a.do in ("hold", "release") and a.at - last_edge < MIN_GAP - 1e-9:
            problems.append(
                f"{path}: {a.do} at {a.at:g} s is less than {MIN_GAP:g} s after the "
                f"{'release' if a.do == 'hold' else 'hold'} before it (the robot would not notice)"
            )
        if a.do == "hold":
            if held:
                problems.append(f"{path}: hold at {a.at:g} s but the robot is held already")
            held = True
            last_edge = a.at
        elif a.do == "release":
            if not held:
                problems.append(f"{path}: release at {a.at:g} s but the robot is not held")
            held = False
            last_edge = a.at
        elif a.do == "drag":
            if not held:
                problems.append(
                    f"{path}: drag at {a.at:g} s but the robot is not held (add a hold before it)"
                )
            if a.at < drag_until - 1e-9:
                problems.append(
                    f"{path}: drag at {a.at:g} s starts before the previous drag "
                    f"ends ({drag_until:g} s)"
                )
            drag_until = a.at + a.seconds
    return problems


def scenario_from_text(content: str, source: str = "<scenario>") -> Scenario:
    """A scenario from TOML text (a file's, or the one a session header kept)."""
    try:
        data = parse_toml(content)
    except Invalid as exc:
        raise ScenarioError(source, [str(exc)]) from None
    return dataclasses.replace(parse_scenario(data, source), text=content)


def load_scenario(path: str | Path) -> Scenario:
    """A scenario file, checked; every problem names the file and the place.

    Args:
        path: the scenario file (TOML).
    """
    p = Path(path)
    try:
        content = read_text(p)
    except Invalid as exc:
        raise ScenarioError(p.name, [str(exc)]) from None
    return scenario_from_text(content, p.name)


def _shipped() -> dict[str, Any]:
    from importlib import resources

    folder = resources.files("yolo_robot") / "scenarios"
    return {f.name[:-5]: f for f in folder.iterdir() if f.name.endswith(".toml")}


def list_scenarios() -> list[str]:
    return sorted(_shipped())


def find_scenario(name_or_path: str | Path) -> Scenario:
    """A shipped scenario by name (``football``), or a scenario file by path.

    Args:
        name_or_path: a shipped scenario's name, or a file's path.
    """
    shipped = _shipped()
    key = str(name_or_path)
    if key in shipped:
        f = shipped[key]
        return scenario_from_text(f.read_text(encoding="utf-8"), f.name)
    p = Path(name_or_path)
    if p.suffix == ".toml" or path_exists(p):
        return load_scenario(p)
    raise ScenarioError(
        escape(key),
        [f"no such scenario: use one of {', '.join(sorted(shipped))} or a .toml file"],
    )
