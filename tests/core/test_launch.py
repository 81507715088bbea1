"""build_session: one place decides seed, log place, header, sync flashes and time limit."""

from __future__ import annotations

import os
import sys
import threading
from pathlib import Path

import pytest

from tests.research.research_helpers import CONSENT
from yolo_robot.body.fake import FakeBody
from yolo_robot.characters import find_character
from yolo_robot.clock import RealClock, VirtualClock
from yolo_robot.launch import GRACE_SECONDS, SessionSpec, build_session, time_limit
from yolo_robot.log import read_log
from yolo_robot.research.study import StudyInfo
from yolo_robot.scenario import find_scenario


def test_the_defaults_are_a_simulated_virtual_session_with_a_logged_random_seed() -> None:
    mickey = find_character("mickey")
    session = build_session(SessionSpec(mickey))
    assert session.clock.name == "virtual" and session.body.name == "sim"
    assert isinstance(session.seed, int) and session.log.path is None
    assert session.max_seconds == mickey.creativity.total_seconds + GRACE_SECONDS
    result = session.run()
    head = session.log.records[0]
    assert head["seed"] == session.seed and result.reason in ("story_end", "time_limit")


def test_a_scenario_plays_the_child_names_the_session_and_bounds_it() -> None:
    mickey, football = find_character("mickey"), find_scenario("football")
    a = build_session(SessionSpec(mickey, scenario=football, seed=3))
    b = build_session(SessionSpec(mickey, scenario=football, seed=3))
    limit = football.last_time + mickey.creativity.total_seconds + GRACE_SECONDS
    assert a.max_seconds == limit == time_limit(mickey, football, VirtualClock())
    assert a.run().reason == "story_end"
    b.run()
    strip = {"seq", "wall", "session_id", "started_at"}
    same = [[{k: v for k, v in r.items() if k not in strip} for r in s.log.records] for s in (a, b)]
    assert same[0] == same[1]  # the same spec plays the same story
    assert a.log.records[0]["scenario"] == "football"


def test_a_real_clock_without_a_scripted_child_is_never_stopped_on_time() -> None:
    mickey = find_character("mickey")
    assert (
        build_session(SessionSpec(mickey, body=FakeBody(), clock=RealClock())).max_seconds is None
    )
    spec = SessionSpec(mickey, body=FakeBody(), max_seconds=2.0)
    assert build_session(spec).max_seconds == 2.0


def test_the_log_goes_to_the_file_else_the_study_place_else_the_folder(tmp_path: Path) -> None:
    mickey = find_character("mickey")
    given = build_session(SessionSpec(mickey, log=tmp_path / "x.jsonl", log_dir=tmp_path))
    assert given.log.path == tmp_path / "x.jsonl"
    dated = build_session(SessionSpec(mickey, seed=5, log_dir=tmp_path))
    assert dated.log.path is not None and dated.log.path.name.endswith("-mickey-seed5.jsonl")
    study = StudyInfo("P07", study_mode=True, consent_date=CONSENT)
    s = build_session(SessionSpec(mickey, log_dir=tmp_path, study=study, session_id="abc"))
    assert s.log.path is not None and s.log.path.parent == tmp_path / "P07"
    assert s.log.path.name.startswith("P07_") and s.log.path.name.endswith("_abc.jsonl")


def test_a_study_session_gets_its_header_sync_flashes_and_fsync(tmp_path: Path) -> None:
    mickey = find_character("mickey")
    study = StudyInfo("P07", condition="c1", study_mode=True, consent_date=CONSENT)
    spec = SessionSpec(
        mickey, scenario=find_scenario("taps"), seed=1, log_dir=tmp_path, study=study
    )
    session = build_session(spec)
    assert session.log.fsync and session.sync is not None
    session.run()
    assert session.log.path is not None
    records = list(read_log(session.log.path))
    head = records[0]
    assert (head["participant_id"], head["condition"], head["study_mode"]) == ("P07", "c1", True)
    assert [r["which"] for r in records if r["type"] == "sync"] == ["start", "end"]
    off = build_session(SessionSpec(mickey, study=StudyInfo("P07"), fsync=False))
    assert not off.log.fsync and off.sync is None


def test_metadata_and_listeners_reach_the_session() -> None:
    seen: list[str] = []
    ticks: list[float] = []
    spec = SessionSpec(
        find_character("mickey"),
        metadata={"app": "test"},
        max_seconds=0.1,
        log_listeners=(lambda r: seen.append(r["type"]),),
        tick_listeners=(lambda s, d: ticks.append(s.now),),
    )
    session = build_session(spec)
    session.run()
    assert session.log.records[0]["app"] == "test"
    assert seen[0] == "session_start" and seen[-1] == "session_end"
    assert ticks[:3] == pytest.approx([0.0, 0.02, 0.04])


def test_a_session_thread_runs_stops_and_says_why_it_ended() -> None:
    from yolo_robot.clock import AdjustableClock, ManualTime
    from yolo_robot.launch import SessionThread

    wall = ManualTime()
    clock = AdjustableClock(paused=True, wall=wall)
    session = build_session(SessionSpec(find_character("mickey"), clock=clock, body=FakeBody()))
    ended: list[str] = []
    thread = SessionThread(session, on_end=ended.append)
    thread.start()
    assert thread.alive and thread.reason is None
    thread.stop("panel_stop")  # lets the paused clock go at once
    assert thread.join(10.0)
    assert thread.reason == ended[0] == "panel_stop"
    assert session.log.records[-1]["type"] == "session_end"
    assert session.body.wheels.command.is_stopped  # type: ignore[attr-defined]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="per-thread nice is Linux's")
def test_a_session_thread_can_play_below_the_other_threads_of_its_process() -> None:
    """A simulated robot's play yields to its network thread: that thread only, not the
    process, and a thread never raises its priority back (that would need a privilege)."""
    from yolo_robot.clock import AdjustableClock, ManualTime
    from yolo_robot.launch import SessionThread, lower_thread_priority

    before = os.getpriority(os.PRIO_PROCESS, 0)
    session = build_session(
        SessionSpec(
            find_character("mickey"),
            clock=AdjustableClock(paused=True, wall=ManualTime()),
            body=FakeBody(),
        )
    )
    seen: list[int] = []

    def ended(reason: str) -> None:  # in the session's own thread
        seen.append(os.getpriority(os.PRIO_PROCESS, threading.get_native_id()))

    thread = SessionThread(session, on_end=ended, nice=19)
    thread.start()
    thread.stop("panel_stop")
    assert thread.join(10.0)
    assert seen == [19]
    assert os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) == before
    lowered: list[bool] = []

    def twice() -> None:
        lowered.append(lower_thread_priority(19))
        lowered.append(lower_thread_priority(before))  # higher again: refused, nothing done
        lowered.append(os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) == 19)

    t = threading.Thread(target=twice)
    t.start()
    t.join()
    assert lowered == [before < 19, False, True]


def test_a_session_is_built_only_by_build_session_in_the_package_and_benchmarks() -> None:
    """``Session(`` is called in one place in src/ and benchmarks/: `build_session`."""
    import ast

    root = Path(__file__).resolve().parents[2]
    calls: list[str] = []

    class Calls(ast.NodeVisitor):
        def __init__(self, where: str) -> None:
            self.where, self.scope = where, ["<module>"]

        def visit_FunctionDef(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
            self.scope.append(node.name)
            self.generic_visit(node)
            self.scope.pop()

        visit_AsyncFunctionDef = visit_FunctionDef  # noqa: N815 - ast.NodeVisitor spelling

        def visit_Call(self, node: ast.Call) -> None:
            f = node.func
            name = (
                f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""
            )
            if name == "Session":
                calls.append(f"{self.where}:{self.scope[-1]}")
            self.generic_visit(node)

    for folder in ("src", "benchmarks"):
        for path in sorted((root / folder).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
            Calls(path.relative_to(root).as_posix()).visit(tree)
    assert calls == ["src/yolo_robot/launch.py:build_session"]


def test_a_session_has_no_seed_clock_or_log_of_its_own() -> None:
    """The builder resolves them: leaving one out of ``Session`` is an error, not a default."""
    import dataclasses

    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.log import SessionLog
    from yolo_robot.session import Session

    fields = {f.name: f for f in dataclasses.fields(Session)}
    for name in ("clock", "seed", "log"):
        f = fields[name]
        assert f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    with pytest.raises(TypeError, match="seed"):
        Session(  # type: ignore[call-arg]
            find_character("mickey"), SimBody(SimWorld()), clock=VirtualClock(), log=SessionLog()
        )
