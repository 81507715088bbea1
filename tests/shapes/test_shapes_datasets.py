"""Trace files: the original's format read safely, the project's JSON Lines both ways."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yolo_robot.errors import TraceError, YoloError
from yolo_robot.shapes import synth
from yolo_robot.shapes.build_default_model import read_dev
from yolo_robot.shapes.datasets import Trace, read_jsonl, read_original, read_traces, write_jsonl
from yolo_robot.vocab import Shape


def _original_line(points: np.ndarray, label: str) -> str:
    pts = ", ".join(f"({int(x)}, {int(y)})" for x, y in points)
    return f"[{pts}, '{label}']"


def test_reads_the_original_format(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    a = synth.generate(Shape.SPIKES, rng)
    b = synth.generate(Shape.LOOPS, rng)
    f = tmp_path / "train.txt"
    f.write_text(_original_line(a, "spikes") + "\n\n" + _original_line(b, "loops") + "\n")
    traces = read_original(f)
    assert [t.label for t in traces] == [Shape.SPIKES, Shape.LOOPS]
    np.testing.assert_array_equal(traces[0].points, a)
    assert traces[1].source == "train.txt:3"
    assert read_traces(f)[0].label is Shape.SPIKES


def test_the_benchmarks_read_the_dev_traces_or_say_where_they_are_missing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(2)
    a = synth.generate(Shape.RECT, rng)
    data = tmp_path / "data" / "yolo-traces"
    data.mkdir(parents=True)
    (data / "dev.txt").write_text(_original_line(a, "rect") + "\n")
    monkeypatch.setenv("YOLO_SHARED_DIR", str(tmp_path))
    x, y = read_dev()
    assert y == [Shape.RECT]
    np.testing.assert_array_equal(x[0], a)
    missing = tmp_path / "elsewhere.txt"
    with pytest.raises(FileNotFoundError, match=f"no real traces at {missing}"):
        read_dev(missing)


def test_bad_original_lines_are_reported_with_their_numbers(tmp_path: Path) -> None:
    f = tmp_path / "bad.txt"
    f.write_text(
        "[(0, 0), (5, 5), 'spikes']\n"
        "[(0, 0), (5, 5), 'squiggle']\n"
        "__import__('os').system('echo pwned')\n"
        "[(0, 0), (5,), 'rect']\n"
        "[(0, 0), (1, 2)\n"
    )
    with pytest.raises(TraceError) as err:
        read_original(f)
    text = str(err.value)
    assert isinstance(err.value, YoloError) and isinstance(err.value, ValueError)
    assert "line 1" not in text
    for no in (2, 3, 4, 5):
        assert f"line {no}:" in text
    assert "squiggle" in text and str(f) in text
    assert len(err.value.problems) == 4


def test_jsonl_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(2)
    pts = synth.generate(Shape.RECT, rng)
    stamps = tuple(i * 0.02 for i in range(len(pts)))
    traces = [Trace(Shape.RECT, pts, "synth", stamps), Trace(Shape.CIRCLE, pts[:5], "x")]
    f = tmp_path / "t.jsonl"
    write_jsonl(f, traces)
    write_jsonl(f, traces[:1], append=True)
    back = read_jsonl(f)
    assert [t.label for t in back] == [Shape.RECT, Shape.CIRCLE, Shape.RECT]
    np.testing.assert_array_equal(back[0].points, pts)
    assert back[0].timestamps == pytest.approx(stamps)
    assert back[1].timestamps is None
    assert read_traces(f)[1].source == "x"


def test_bad_jsonl_lines_are_reported_with_their_numbers(tmp_path: Path) -> None:
    f = tmp_path / "bad.jsonl"
    f.write_text(
        '{"label": "loops", "points": [[0, 0], [3, 4]]}\n'
        "not json\n"
        '{"label": "none", "points": [[0, 0]]}\n'
        '{"label": "rect", "points": [[0, "a"]]}\n'
        '{"label": "rect", "points": [[0, 0], [1, 1]], "timestamps": [0.0]}\n'
        "[1, 2]\n"
    )
    with pytest.raises(TraceError) as err:
        read_jsonl(f)
    for no in (2, 3, 4, 5, 6):
        assert f"line {no}:" in str(err.value)
    assert "line 1:" not in str(err.value)


def test_missing_or_binary_files_are_trace_errors(tmp_path: Path) -> None:
    with pytest.raises(TraceError, match="cannot read"):
        read_original(tmp_path / "absent.txt")
    b = tmp_path / "bin.txt"
    b.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(TraceError):
        read_traces(b)
