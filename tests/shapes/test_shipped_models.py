"""Two shipped models: ``gesture`` (synthetic traces, seven shapes) for the simulator and the
panel, ``robot`` (the real robot's dev traces, their five shapes) for the Pi body."""

from __future__ import annotations

import hashlib
from collections import Counter
from importlib import resources
from pathlib import Path

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.shapes import load_recognizer
from yolo_robot.shapes.base import FixedRecognizer, reportable_shapes
from yolo_robot.shapes.build_default_model import ATTRIBUTION, dev_path, read_dev
from yolo_robot.shapes.build_default_model import main as build_main
from yolo_robot.shapes.model import SHIPPED_MODELS
from yolo_robot.vocab import Shape

FIVE = (Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT)


def _shipped(name: str) -> bytes:
    return (resources.files("yolo_robot.shapes") / "models" / SHIPPED_MODELS[name]).read_bytes()


def test_both_ship_with_their_data_and_attribution() -> None:
    gesture, robot = load_recognizer("gesture"), load_recognizer("robot")
    assert (gesture.model_name, robot.model_name) == ("gesture", "robot")
    assert load_recognizer(None).model_sha256 == gesture.model_sha256  # None: gesture
    assert gesture.shapes == tuple(Shape.drawable())
    assert robot.shapes == FIVE  # what the real traces hold: no circle, no forward_and_back
    assert robot.info["recipe"] == "robot" and robot.info["attribution"] == ATTRIBUTION
    assert robot.info["data"].startswith("213 dev traces (dev.txt, sha256 ")
    assert gesture.info["recipe"] == "synthetic"
    assert gesture.info["data"] == "synthetic: 1000 per shape, seed 2026"
    assert "no recorded traces" in gesture.info["attribution"]
    assert len(_shipped("robot")) < 256 * 1024  # small enough to commit and ship


def test_the_labels_a_model_can_report() -> None:
    robot = load_recognizer("robot")
    assert reportable_shapes(robot) == FIVE
    assert reportable_shapes(robot.restricted([Shape.LOOPS, Shape.CIRCLE])) == (Shape.LOOPS,)
    assert reportable_shapes(FixedRecognizer(Shape.LOOPS)) == tuple(Shape.drawable())


def test_old_logs_name_the_gesture_model_as_default() -> None:
    assert load_recognizer("default:default.npz").model_name == "gesture"


def _dev() -> Path:
    path = dev_path()
    if not path.is_file():
        pytest.skip(f"needs the CC BY dev traces at {path} (the shared folder, YOLO_SHARED_DIR)")
    return path


def test_the_robot_model_is_rebuilt_byte_for_byte(tmp_path: Path) -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    _dev()
    out = tmp_path / "robot.npz"
    assert build_main(["--model", "robot", "--out", str(out)]) == 0
    assert hashlib.sha256(out.read_bytes()).digest() == hashlib.sha256(_shipped("robot")).digest()


def test_shapes_evaluate_by_model_name(capsys: pytest.CaptureFixture[str]) -> None:
    path = _dev()
    traces, labels = read_dev(path)
    assert main(["shapes", "evaluate", "--model", "robot", "--data", str(path)]) == 0
    out = capsys.readouterr().out
    first = out.splitlines()[0]
    assert first.startswith("213 traces, accuracy ") and first.endswith("(model robot)")
    assert "precision" in out and "confusion" in out
    # The five shapes the real traces hold; the robot model never answers another.
    assert Counter(labels).keys() == set(FIVE)
    robot = load_recognizer("robot")
    assert {robot.classify(t).shape for t in traces} <= {*FIVE, Shape.NONE}
    assert main(["shapes", "evaluate", "--model", "gesture", "--data", str(path)]) == 0
    assert capsys.readouterr().out.splitlines()[0].endswith("(model gesture)")
    assert main(["shapes", "evaluate", "--model", "nobody", "--data", str(path)]) == 1
    assert "nobody" in capsys.readouterr().err
