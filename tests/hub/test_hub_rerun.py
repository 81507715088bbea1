"""A simulated robot joined to the hub is seeded like every session and re-runs from its log.

No broker is needed: the robot's sessions are what `joined_controller` makes, the part of
``yolo-robot run --hub`` that plays; the hub only carries their records.
"""

from __future__ import annotations

from pathlib import Path

from yolo_robot.apps.cli import build_parser
from yolo_robot.apps.hub_cli import joined_controller
from yolo_robot.apps.options import session_options
from yolo_robot.clock import Clock, VirtualClock
from yolo_robot.hub.broker import HubLogin
from yolo_robot.log import read_log
from yolo_robot.research.rerun import rerun_log


def _virtual(speed: float, paused: bool) -> Clock:
    return VirtualClock()


def test_a_hub_joined_simulated_session_re_runs_from_its_log(tmp_path: Path) -> None:
    cli = ["run", "--body", "sim", "-c", "mickey", "--scenario", "football"]
    args = build_parser().parse_args([*cli, "--log-dir", str(tmp_path)])
    login = HubLogin("mqtt://127.0.0.1:1883", "robot-7", "secret")
    controller, log_dir = joined_controller(
        args, session_options(args), login, None, clock_factory=_virtual
    )
    assert log_dir == tmp_path
    try:
        controller.start()
        assert controller.wait_ended(60), "a virtual-time story did not end"
    finally:
        controller.shutdown()
    (path,) = sorted(tmp_path.glob("*.jsonl"))
    records = list(read_log(path))
    header, end = records[0], records[-1]
    assert header["hub_robot"] == "robot-7" and header["scenario"] == "football"
    assert isinstance(header["seed"], int) and header["body"] == "sim"
    assert end["type"] == "session_end" and end["reason"] == "story_end"
    touches = [r for r in records if r["type"] == "touch_start"]
    assert touches, "the scenario's child never touched the robot"
    result = rerun_log(path)
    assert result.differences == [] and result.compared == len(records)
