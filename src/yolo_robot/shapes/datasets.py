"""Labelled movement traces on disk: the original's training file and the project's JSONL.

The original stored one Python literal per line (spec §9) and ``eval``-ed it; here each line
goes through `ast.literal_eval`, which cannot run code, and every bad line is reported
with its number in one `TraceError`, so a file is fixed in one pass.

The project's own format is JSON Lines, one trace per line:

    {"label": "spikes", "points": [[0, 0], [5, 7], ...], "source": "synth:seed=1",
     "timestamps": [0.0, 0.02, ...]}

``timestamps`` is optional (seconds, one per point).
"""

from __future__ import annotations

import ast
import json
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from yolo_robot.checks import Invalid, number, parse_json, read_text, show
from yolo_robot.errors import TraceError
from yolo_robot.shapes.geometry import Array
from yolo_robot.vocab import Shape

__all__ = [
    "Trace",
    "labels_of",
    "read_jsonl",
    "read_original",
    "read_traces",
    "write_jsonl",
]

_MAX_PROBLEMS = 50


@dataclass(frozen=True)
class Trace:
    """One recorded (or generated) movement with its label."""

    label: Shape
    points: Array
    source: str = ""
    timestamps: tuple[float, ...] | None = field(default=None)

    def to_json(self) -> str:
        """One JSONL line (integers stay integers, so files from the sensor stay compact)."""
        pts = [[_num(x), _num(y)] for x, y in self.points.tolist()]
        obj: dict[str, object] = {"label": self.label.value, "points": pts, "source": self.source}
        if self.timestamps is not None:
            obj["timestamps"] = [round(t, 6) for t in self.timestamps]
        return json.dumps(obj, separators=(",", ":"))


def _num(v: float) -> int | float:
    return int(v) if float(v).is_integer() else v


def labels_of(traces: Iterable[Trace]) -> list[Shape]:
    return [t.label for t in traces]


#: Largest trace file read, and the largest coordinate (sensor counts) and time accepted.
MAX_TRACE_FILE_BYTES = 256 * 1024 * 1024
MAX_COORDINATE = 1e9
_COORD = number(-MAX_COORDINATE, MAX_COORDINATE, what="a coordinate")
_STAMP = number(0, 1e7, what="a time in seconds")


def _points(raw: object) -> Array | str:
    """Validate a list of (x, y) numbers; a string return is the problem found."""
    if not isinstance(raw, list | tuple):
        return "points must be a list of [x, y] pairs"
    out: list[tuple[float, float]] = []
    for i, p in enumerate(raw):
        if (
            not isinstance(p, list | tuple)
            or len(p) != 2
            or not all(isinstance(c, int | float) and not isinstance(c, bool) for c in p)
        ):
            return f"point {i} is {show(p)}, not an [x, y] pair of numbers"
        try:
            x, y = _COORD(p[0]), _COORD(p[1])
        except Invalid as exc:
            return f"point {i}: {exc}"
        out.append((x, y))
    if not out:
        return "a trace needs at least one point"
    return np.asarray(out, dtype=np.float64)


def _label(raw: object) -> Shape | str:
    try:
        shape = Shape.parse(raw)
    except ValueError:
        return f"label {show(raw)} is not one of {', '.join(s.value for s in Shape.drawable())}"
    if shape is Shape.NONE:
        return "label 'none' is not a shape to learn"
    return shape


def _raise_if(path: str, problems: list[str]) -> None:
    if problems:
        if len(problems) > _MAX_PROBLEMS:
            extra = len(problems) - _MAX_PROBLEMS
            problems = [*problems[:_MAX_PROBLEMS], f"... and {extra} more"]
        raise TraceError(path, problems)


def _read_lines(path: str | os.PathLike[str]) -> list[str]:
    try:
        return read_text(path, MAX_TRACE_FILE_BYTES).splitlines()
    except Invalid as exc:
        raise TraceError(str(path), [str(exc)]) from None


def read_original(path: str | os.PathLike[str]) -> list[Trace]:
    """Read the original's format: ``[(x, y), ..., 'label']`` per line; blank lines skipped."""
    name = str(path)
    traces: list[Trace] = []
    problems: list[str] = []
    for no, line in enumerate(_read_lines(path), start=1):
        text = line.strip()
        if not text:
            continue
        try:
            value = ast.literal_eval(text)
        except (ValueError, SyntaxError, MemoryError, RecursionError):
            problems.append(f"line {no}: not a Python literal list of points and a label")
            continue
        if not isinstance(value, list | tuple) or len(value) < 2:
            problems.append(f"line {no}: expected [(x, y), ..., 'label']")
            continue
        label = _label(value[-1])
        pts = _points(list(value[:-1]))
        if not isinstance(label, Shape):
            problems.append(f"line {no}: {label}")
        if isinstance(pts, str):
            problems.append(f"line {no}: {pts}")
        if isinstance(label, Shape) and not isinstance(pts, str):
            traces.append(Trace(label, pts, f"{Path(name).name}:{no}"))
    _raise_if(name, problems)
    return traces


def read_jsonl(path: str | os.PathLike[str]) -> list[Trace]:
    """Read the project's JSON Lines traces; blank lines skipped."""
    name = str(path)
    traces: list[Trace] = []
    problems: list[str] = []
    for no, line in enumerate(_read_lines(path), start=1):
        text = line.strip()
        if not text:
            continue
        try:
            obj = parse_json(text)
        except Invalid as exc:
            problems.append(f"line {no}: {exc}")
            continue
        if not isinstance(obj, dict):
            problems.append(f"line {no}: expected an object with label and points")
            continue
        here: list[str] = []
        label = _label(obj.get("label"))
        pts = _points(obj.get("points"))
        if not isinstance(label, Shape):
            here.append(label)
        if isinstance(pts, str):
            here.append(pts)
        source = obj.get("source", "")
        if not isinstance(source, str) or len(source) > 1000:
            here.append("source must be a string of at most 1000 characters")
        stamps_raw = obj.get("timestamps")
        stamps: tuple[float, ...] | None = None
        if stamps_raw is not None:
            if not isinstance(stamps_raw, list) or not all(
                isinstance(t, int | float) and not isinstance(t, bool) and 0 <= t <= 1e7
                for t in stamps_raw
            ):
                here.append("timestamps must be a list of times in seconds (0 to 1e7)")
            elif not isinstance(pts, str) and len(stamps_raw) != len(pts):
                here.append(f"{len(stamps_raw)} timestamps for {len(pts)} points")
            else:
                stamps = tuple(float(t) for t in stamps_raw)
        if here:
            problems.extend(f"line {no}: {p}" for p in here)
            continue
        assert isinstance(label, Shape) and not isinstance(pts, str)
        traces.append(Trace(label, pts, str(source) or f"{Path(name).name}:{no}", stamps))
    _raise_if(name, problems)
    return traces


def read_traces(path: str | os.PathLike[str]) -> list[Trace]:
    """Read either format: ``.jsonl``/``.json`` as JSON Lines, anything else sniffed.

    A file whose first non-blank character is ``{`` is JSON Lines, else the original format.
    A file without any trace is refused: "accuracy 0.0 %" of nothing helps nobody.
    """
    name = str(path)
    traces: list[Trace] = []
    if name.endswith((".jsonl", ".json")):
        traces = read_jsonl(path)
    else:
        for line in _read_lines(path):
            if line.strip():
                is_jsonl = line.lstrip().startswith("{")
                traces = read_jsonl(path) if is_jsonl else read_original(path)
                break
    if not traces:
        raise TraceError(name, ["no traces in the file (it is empty)"])
    return traces


def write_jsonl(
    path: str | os.PathLike[str], traces: Sequence[Trace], *, append: bool = False
) -> None:
    """Write traces as JSON Lines (``append`` adds to an existing recording file)."""
    with open(path, "a" if append else "w", encoding="utf-8") as fh:
        for t in traces:
            fh.write(t.to_json() + "\n")
