"""The robot answers with the robot model; the config and the command line can override it,
and the session log's header names the model used."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.robot_cli import cmd_run
from yolo_robot.body.base import Body
from yolo_robot.body.pi import Detection, PiBody, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels
from yolo_robot.body.sim import SimBody
from yolo_robot.clock import VirtualClock
from yolo_robot.log import read_log
from yolo_robot.shapes.model import SHIPPED_MODELS

from .test_robot_commands import run_args


def test_each_body_names_its_own_shipped_model() -> None:
    assert PiBody.shapes_model == "robot" and SimBody.shapes_model == "gesture"
    assert Body.shapes_model == "gesture"
    assert {PiBody.shapes_model, SimBody.shapes_model} == set(SHIPPED_MODELS)


def _header_model(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path, config: str | None, **kw: Any
) -> str:
    body = build_pi_body(
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7, 4),
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    logs = tmp_path / "logs"
    cmd_run(
        run_args(log_dir=str(logs), config=config, **kw),
        detection=Detection(True, "Raspberry Pi 4 Model B"),
        body=body,
        clock=VirtualClock(),
        max_seconds=0.5,
    )
    (log_file,) = logs.glob("*.jsonl")
    header = next(iter(read_log(log_file)))
    name: str = header["shapes_model"]["name"]
    return name


@pytest.mark.parametrize(
    ("shapes_section", "cli", "want"),
    [
        (None, None, "robot"),  # the body chooses
        ('model = "gesture"', None, "gesture"),  # the config overrides it
        ('model = "gesture"', "robot", "robot"),  # the command line overrides both
        (None, "gesture", "gesture"),
    ],
)
def test_run_on_the_robot_logs_the_model_it_answered_with(
    factory: Any,
    tree: FakeDeviceTree,
    tmp_path: Path,
    shapes_section: str | None,
    cli: str | None,
    want: str,
) -> None:
    config = None
    if shapes_section is not None:
        config = tmp_path / "robot.toml"
        config.write_text(f"[shapes]\n{shapes_section}\n", encoding="utf-8")
    name = _header_model(factory, tree, tmp_path, str(config) if config else None, shapes_model=cli)
    assert name == want


def test_a_model_file_relative_to_the_config(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    from importlib import resources

    model = tmp_path / "mine.npz"
    model.write_bytes((resources.files("yolo_robot.shapes") / "models" / "robot.npz").read_bytes())
    config = tmp_path / "robot.toml"
    config.write_text('[shapes]\nmodel = "mine.npz"\n', encoding="utf-8")
    assert _header_model(factory, tree, tmp_path, str(config)) == str(model)
