from __future__ import annotations

import json
import math
import random
import tomllib
from pathlib import Path

import pytest

from yolo_robot.behaviors import Blink, Move, Output, StartContext
from yolo_robot.body.fake import FakeBody
from yolo_robot.body.sim import COUNTS_PER_METRE, SimBody, SimWorld
from yolo_robot.characters import Character, GeneralProfile, find_character
from yolo_robot.clock import RealClock, VirtualClock
from yolo_robot.errors import ScenarioError
from yolo_robot.log import SessionLog, read_log
from yolo_robot.scenario import find_scenario, list_scenarios, load_scenario, parse_scenario
from yolo_robot.session import Session

from ..conftest import play, touches


def scenario(text: str) -> object:
    return parse_scenario(tomllib.loads(text), "bad.toml")


def test_shipped_scenarios_load() -> None:
    assert {"football", "alone", "taps"} <= set(list_scenarios())
    football = find_scenario("football")
    dos = [a.do for a in football.actions]
    assert dos.count("hold") == dos.count("release") == dos.count("drag") == 13
    shapes = [a.shape.value for a in football.actions if a.shape is not None]
    assert set(shapes) == {"straight", "spikes"}


def test_scenario_errors_name_the_file_the_action_and_the_problem() -> None:
    with pytest.raises(ScenarioError) as info:
        scenario(
            '[[actions]]\nat = 1.0\ndo = "hold"\n'
            '[[actions]]\nat = -2\ndo = "jump"\n'
            '[[actions]]\nat = 2.0\ndo = "drag"\nshape = "loop"\n'
            '[[actions]]\nat = 3.0\ndo = "release"\nshape = "spikes"\n'
        )
    problems = info.value.problems
    assert "actions[1].at: must be a time in seconds from 0 to 86400, got -2" in problems
    assert "actions[1].do: 'jump' is not one of hold, drag, release" in problems
    assert any(p.startswith("actions[2].shape: 'loop' is not one of spikes") for p in problems)
    assert "actions[3].shape: only a drag takes shape" in problems
    assert str(info.value).startswith("bad.toml: ")


def test_impossible_sequences_are_refused() -> None:
    with pytest.raises(ScenarioError) as info:
        scenario(
            '[[actions]]\nat = 1.0\ndo = "drag"\nshape = "spikes"\n'
            '[[actions]]\nat = 2.0\ndo = "release"\n'
        )
    assert info.value.problems == [
        "actions[0]: drag at 1 s but the robot is not held (add a hold before it)",
        "actions[1]: release at 2 s but the robot is not held",
    ]
    with pytest.raises(ScenarioError, match="comes before the previous action"):
        scenario('[[actions]]\nat = 3.0\ndo = "hold"\n[[actions]]\nat = 2.0\ndo = "release"\n')
    with pytest.raises(ScenarioError, match="missing or empty"):
        scenario('name = "x"\n')


def test_missing_file_and_bad_toml(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot read file"):
        load_scenario(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[[actions]\n")
    with pytest.raises(ScenarioError, match=r"bad\.toml: not valid TOML"):
        load_scenario(bad)


def test_a_drag_of_points_reaches_the_planner_as_sensor_counts() -> None:
    sc = scenario(
        '[[actions]]\nat = 1.0\ndo = "hold"\n'
        '[[actions]]\nat = 1.0\ndo = "drag"\npoints = [[0, 0], [400, 0], [400, 300]]\n'
        'seconds = 2.0\n[[actions]]\nat = 4.0\ndo = "release"\n'
    )
    world = SimWorld(sc.child_actions(random.Random(1)))  # type: ignore[attr-defined]
    s = Session(
        find_character("neutral"),
        SimBody(world),
        clock=VirtualClock(),
        log=SessionLog(None),
        seed=1,
        max_seconds=4.5,
    )
    s.run()
    assert s.planner.last_path[-1] == (400.0, 300.0)
    assert (world.x, world.y) == pytest.approx((400 / COUNTS_PER_METRE, 300 / COUNTS_PER_METRE))


def test_the_robot_drives_where_its_wheels_push_it() -> None:
    ch = Character("mover", GeneralProfile(idle=Move("straight", 90, "forward", 1, 2.0)))
    p = play(ch, touches((1.0, 1.5)), max_seconds=3.6)
    # idle starts at 1.5 s and drives +x for 2 s; outer wheels at 90 % duty
    x, y = p.world.x, p.world.y
    assert y == pytest.approx(0.0, abs=1e-9)
    assert x > 0.2
    assert p.world.trail[-1][0] <= 3.6


class Exploding(Blink):
    def sample(self, t: float, ctx: StartContext) -> Output:
        if t > 0.5:
            raise RuntimeError("light driver fault")
        return super().sample(t, ctx)


def test_an_exception_in_a_behaviour_stops_the_robot_and_is_logged(tmp_log: Path) -> None:
    ch = Character(
        "boom",
        GeneralProfile(
            hello=Exploding("instant", "red", seconds=5.0) + Move("straight", 90, "forward", 1, 5.0)
        ),
    )
    body = FakeBody()
    body.touch.touched = True
    s = Session(ch, body, clock=VirtualClock(), seed=1, log=SessionLog(tmp_log), max_seconds=10)
    s.tick_listeners.append(lambda sess, d: setattr(body.touch, "touched", sess.now < 1.0))
    with pytest.raises(RuntimeError, match="light driver fault"):
        s.run()
    assert body.wheels.command.is_stopped and body.lights.state.is_off
    assert any(not c.is_stopped for c in body.wheels.history)  # it was driving before
    end = list(read_log(tmp_log))[-1]
    assert end["type"] == "session_end"
    assert end["reason"] == "error: RuntimeError: light driver fault"


def test_a_stop_request_ends_the_session_safely() -> None:
    body = FakeBody()
    s = Session(
        find_character("exuberant"), body, clock=VirtualClock(), log=SessionLog(None), seed=1
    )
    s.tick_listeners.append(
        lambda sess, d: sess.request_stop("stop_button") if sess.now >= 2 else None
    )
    r = s.run()
    assert r.reason == "stop_button" and r.seconds == 2.0
    assert body.wheels.command.is_stopped and body.lights.state.is_off


def test_the_log_is_json_lines_flushed_per_event(tmp_log: Path) -> None:
    seen: list[int] = []
    log = SessionLog(tmp_log)
    log.listeners.append(lambda r: seen.append(len(tmp_log.read_text().splitlines())))
    sc = scenario(touches((1.0, 3.0)))
    world = SimWorld(sc.child_actions(random.Random(1)))  # type: ignore[attr-defined]
    Session(
        find_character("exuberant"),
        SimBody(world),
        clock=VirtualClock(),
        seed=1,
        log=log,
        max_seconds=20,
    ).run()
    records = [json.loads(x) for x in tmp_log.read_text().splitlines()]
    assert records == log.records
    assert seen == list(range(1, len(records) + 1))  # each event on disk before the next
    start = records[0]
    assert start["type"] == "session_start" and start["seed"] == 1
    assert start["character"] == "Exuberant" and start["clock"] == "virtual"
    # yolo-robot, Python and the tracked libraries this process loaded (the ones that ran)
    from importlib.metadata import version

    from yolo_robot.provenance import TRACKED_LIBRARIES, library_versions

    extra = set(start["versions"]) - {"yolo_robot", "python"}
    assert {"yolo_robot", "python"} <= set(start["versions"])
    assert extra <= set(TRACKED_LIBRARIES.values())
    ran = library_versions({"numpy": object(), "gpiozero": object()})
    assert (ran["numpy"], ran["gpiozero"]) == (version("numpy"), version("gpiozero"))
    assert "evdev" not in ran and "starlette" not in ran  # not loaded: not named
    assert {r["type"] for r in records} >= {
        "touch_start",
        "touch_end",
        "phase",
        "behavior_start",
        "behavior_end",
        "session_end",
    }
    assert all(isinstance(r["t"], float | int) and math.isfinite(r["t"]) for r in records)


def test_the_header_names_the_checkouts_commit_and_whether_tracked_files_differ(
    tmp_path: Path,
) -> None:
    """One ``git status`` gives both; no commit yet, or no checkout, is no ``git`` record."""
    import shutil
    import subprocess

    from yolo_robot.provenance import git_setup

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    here = tmp_path / "src" / "yolo_robot" / "provenance.py"
    here.parent.mkdir(parents=True)
    here.write_text("")
    (tmp_path / "pyproject.toml").write_text("")

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t", *args],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()

    assert git_setup.__wrapped__(here) is None  # not a checkout
    git("init", "-q")
    assert git_setup.__wrapped__(here) is None  # a checkout with no commit
    git("add", "-A")
    git("commit", "-q", "-m", "one")
    commit = git("rev-parse", "HEAD")
    assert git_setup.__wrapped__(here) == {"commit": commit, "modified": False}
    (tmp_path / "untracked.txt").write_text("not tracked: not a change")
    assert git_setup.__wrapped__(here) == {"commit": commit, "modified": False}
    (tmp_path / "pyproject.toml").write_text("[project]\n")
    assert git_setup.__wrapped__(here) == {"commit": commit, "modified": True}


def test_a_truncated_last_line_is_tolerated(tmp_log: Path) -> None:
    tmp_log.write_text('{"t": 0, "type": "session_start"}\n{"t": 1.0, "type": "tou')
    assert [r["type"] for r in read_log(tmp_log)] == ["session_start"]


def test_real_time_runs_at_the_fixed_rate_without_busy_waiting() -> None:
    s = Session(
        find_character("exuberant"),
        FakeBody(),
        log=SessionLog(None),
        clock=RealClock(),
        seed=1,
        rate=50,
        max_seconds=0.5,
    )
    r = s.run()
    # Every tick slot at 50 Hz up to the last one (t >= 0.5 s) ran, or was skipped
    # because the machine was late: a loaded machine skips some (26 on an idle one), and
    # the loop never runs them late in a burst.
    last = round(s.now * 50)
    assert s.now >= 0.5 and r.ticks + r.timing.skipped == last + 1
    assert r.timing.wall_seconds >= 0.5
    assert r.timing.cpu_seconds < r.timing.wall_seconds  # it slept between ticks


def test_a_hold_right_after_a_release_is_refused() -> None:
    with pytest.raises(ScenarioError) as info:
        scenario(touches((1.0, 3.0), (3.0, 4.0)))
    assert info.value.problems == [
        "actions[2]: hold at 3 s is less than 0.05 s after the release before it "
        "(the robot would not notice)"
    ]
    with pytest.raises(ScenarioError, match=r"release at 5 s is less than 0\.05 s after the hold"):
        scenario(touches((5.0, 5.0)))


def test_a_failing_log_listener_is_dropped_and_the_story_goes_on(
    capsys: pytest.CaptureFixture[str],
) -> None:
    log = SessionLog()
    seen: list[str] = []

    def display(record: dict[str, object]) -> None:
        seen.append(str(record["type"]))
        if record["type"] == "touch_start":
            raise BrokenPipeError("the terminal went away")

    log.listeners.append(display)
    sc = scenario(touches((1.0, 3.0)))
    world = SimWorld(sc.child_actions(random.Random(1)))  # type: ignore[attr-defined]
    r = Session(
        find_character("exuberant"), SimBody(world), clock=VirtualClock(), seed=1, log=log
    ).run()
    assert r.reason == "story_end"
    assert seen[-1] == "touch_start" and log.records[-1]["type"] == "session_end"
    assert "a log listener failed (BrokenPipeError" in capsys.readouterr().err
