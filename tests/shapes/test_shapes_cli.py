"""The ``yolo-robot shapes`` commands, run in-process on generated traces."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest

from yolo_robot.apps import shapes_cli
from yolo_robot.body.fake import FakeOptical
from yolo_robot.shapes import load_recognizer, synth
from yolo_robot.shapes.datasets import Trace, read_jsonl, write_jsonl
from yolo_robot.vocab import Shape


def _parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="yolo-robot")
    shapes_cli.register(top.add_subparsers(dest="command"))
    return top


def _run(argv: list[str], **extra: object) -> int:
    args = _parser().parse_args(argv)
    for k, v in extra.items():
        setattr(args, k, v)
    code: int = args.func(args)
    return code


@pytest.fixture
def traces_file(tmp_path: Path) -> Path:
    rng = np.random.default_rng(42)
    traces = [Trace(s, synth.generate(s, rng), "synth") for s in Shape.drawable() for _ in range(4)]
    f = tmp_path / "t.jsonl"
    write_jsonl(f, traces)
    return f


def test_evaluate_prints_report_and_json(
    traces_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _run(["shapes", "evaluate", "--data", str(traces_file)]) == 0
    out = capsys.readouterr().out
    assert "accuracy" in out and "confusion" in out and "µs" in out
    assert _run(["shapes", "evaluate", "--data", str(traces_file), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["n"] == 28 and rep["accuracy"] > 0.6 and "precision_recall" in rep
    assert _run(["shapes", "evaluate", "--data", str(traces_file), "--original"]) == 0


def test_classify_trace_file_and_points_file(
    traces_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _run(["shapes", "classify", str(traces_file)]) == 0
    assert capsys.readouterr().out.count("labelled") == 28
    pts = tmp_path / "p.json"
    line = [(float(i * 9), float(i * 2)) for i in range(80)]
    pts.write_text(json.dumps(line))
    assert _run(["shapes", "classify", str(pts)]) == 0
    assert capsys.readouterr().out.startswith("straight")


def test_train_writes_a_loadable_model(traces_file: Path, tmp_path: Path) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    out = tmp_path / "m.npz"
    assert (
        _run(["shapes", "train", "--data", str(traces_file), "--synthetic", "3", "--out", str(out)])
        == 0
    )
    rec = load_recognizer(out)
    assert set(rec.classes) == set(Shape.drawable())


def test_train_with_the_rocket_head(tmp_path: Path) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    out = tmp_path / "m.npz"
    assert _run(["shapes", "train", "--synthetic", "6", "--rocket", "--out", str(out)]) == 0
    rec = load_recognizer(out)
    assert rec.rocket is not None and set(rec.classes) == set(Shape.drawable())


def test_train_without_data_fails_cleanly(tmp_path: Path) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    assert _run(["shapes", "train", "--out", str(tmp_path / "m.npz")]) == 2


class ScriptedOptical(FakeOptical):
    """Pushes the steps of a synthetic loop, one per read, like a hand on the sensor."""

    def __init__(self, steps: np.ndarray) -> None:
        super().__init__()
        self.steps = [tuple(int(v) for v in s) for s in steps]

    def read_motion(self) -> tuple[int, int]:
        if self.steps:
            self.push(*self.steps.pop(0))
        return super().read_motion()


def test_record_from_an_injected_sensor(tmp_path: Path) -> None:
    path = synth.generate(Shape.LOOPS, np.random.default_rng(3), points=120)
    sensor = ScriptedOptical(np.diff(path, axis=0))
    t = [0.0]

    def clock() -> float:
        return t[0]

    def sleep(d: float) -> None:
        t[0] += d

    trace = shapes_cli.record_trace(sensor, Shape.LOOPS, seconds=5.0, clock=clock, sleep=sleep)
    np.testing.assert_array_equal(trace.points, path)
    assert trace.timestamps is not None and len(trace.timestamps) == len(path)

    out = tmp_path / "rec.jsonl"
    code = _run(
        ["shapes", "record", "--label", "loops", "--out", str(out), "--seconds", "0.2"],
        sensor=ScriptedOptical(np.diff(path, axis=0)),
    )
    assert code == 0
    back = read_jsonl(out)
    assert back[0].label is Shape.LOOPS and len(back[0].points) > 3


def test_record_with_no_motion_saves_nothing(tmp_path: Path) -> None:
    out = tmp_path / "rec.jsonl"
    code = _run(
        ["shapes", "record", "--label", "rect", "--out", str(out), "--seconds", "0.05"],
        sensor=FakeOptical(),
    )
    assert code == 1 and not out.exists()


def test_evaluate_on_the_training_file_warns_in_sample(
    traces_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    model = tmp_path / "m.npz"
    assert _run(["shapes", "train", "--data", str(traces_file), "--out", str(model)]) == 0
    capsys.readouterr()
    assert _run(["shapes", "evaluate", "--model", str(model), "--data", str(traces_file)]) == 0
    err = capsys.readouterr().err
    assert f"in-sample: the {model} model was trained on this file ({traces_file})" in err
    other = tmp_path / "other.jsonl"
    rng = np.random.default_rng(7)
    write_jsonl(other, [Trace(s, synth.generate(s, rng), "synth") for s in Shape.drawable()])
    assert _run(["shapes", "evaluate", "--model", str(model), "--data", str(other)]) == 0
    assert "in-sample" not in capsys.readouterr().err


def test_the_robot_model_knows_the_file_it_was_trained_on(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from yolo_robot.shapes.build_default_model import dev_path

    robot = load_recognizer("robot")
    assert robot.trained_on() == {"5a70a1e4e78cb5a0"}  # dev.txt, as its info records
    dev = dev_path(None)
    if not dev.is_file():
        pytest.skip(f"the dev traces are not at {dev} (the shared folder)")
    assert _run(["shapes", "evaluate", "--model", "robot", "--data", str(dev)]) == 0
    assert "in-sample: the robot model was trained on this file" in capsys.readouterr().err
