"""STOP wins every race with a restart (start, character switch, upload, study codes).

A restart clears the live session, joins the old thread, makes a body and starts a new
thread; a STOP answered at any moment of that must leave no session running. The
deterministic tests hold the restart at one point with a gate, on sessions whose clocks
stand still (a `ManualTime`); the stress test lands stops at random moments of many real
restarts (the moments are the machine's: that race is what it tests).
"""

from __future__ import annotations

import random
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from importlib import resources

import pytest

from tests.web.conftest import SteppedClient
from tests.web.stepping import clocks_on, run_for
from tests.web.test_web_api import connect
from yolo_robot.body.base import Body
from yolo_robot.body.fake import FakeBody
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.clock import ManualTime
from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController
from yolo_robot.web.panel import StudyCodes


class _GatedBodies:
    """``make_body`` for a controller: every body after the first waits at a gate."""

    def __init__(self, *, gate_make: bool = False, gate_safe_stop: bool = False) -> None:
        self.bodies: list[FakeBody] = []
        self.entered = threading.Event()
        self.gate = threading.Event()
        self.gate_make = gate_make
        self.gate_safe_stop = gate_safe_stop

    def __call__(self) -> Body:
        if self.bodies and self.gate_make:
            self.entered.set()
            assert self.gate.wait(10)
        body = FakeBody()
        if self.gate_safe_stop and not self.bodies:
            plain = body.safe_stop

            def slow_safe_stop() -> None:  # the old session's end holds the restart here
                self.entered.set()
                assert self.gate.wait(10)
                plain()

            body.safe_stop = slow_safe_stop  # type: ignore[method-assign]
        self.bodies.append(body)
        return body


def _in_thread(fn: Callable[[], object]) -> threading.Thread:
    t = threading.Thread(target=fn, daemon=True)
    t.start()
    return t


def _assert_stopped(controller: PanelController) -> None:
    assert controller.wait_ended(5.0), "a session still runs after STOP was answered"
    assert not controller.running
    snap = controller.snapshot()
    assert snap["status"] == "ended" and snap["end_reason"] == "panel_stop", snap


def test_stop_while_the_old_session_is_joined_prevents_the_new_one() -> None:
    bodies = _GatedBodies(gate_safe_stop=True)
    wall = ManualTime()
    controller = PanelController(
        "exuberant", make_body=bodies, seed=1, clock_factory=clocks_on(wall)
    )
    controller.start()
    try:
        restart = _in_thread(controller.start)
        assert bodies.entered.wait(5)  # the restart is joining the old session now
        controller.stop()  # answered at once, although a restart holds its locks
        bodies.gate.set()
        restart.join(5)
        assert not restart.is_alive()
        _assert_stopped(controller)
        assert len(bodies.bodies) == 1  # the void start made no body at all
        assert bodies.bodies[0].wheels.command.is_stopped and bodies.bodies[0].lights.state.is_off
    finally:
        bodies.gate.set()
        controller.shutdown()


def test_stop_while_the_new_body_is_made_ends_that_session_at_once() -> None:
    bodies = _GatedBodies(gate_make=True)
    wall = ManualTime()
    controller = PanelController(
        "exuberant", make_body=bodies, seed=1, clock_factory=clocks_on(wall)
    )
    controller.start()
    try:
        restart = _in_thread(lambda: controller.choose_character("mickey"))
        assert bodies.entered.wait(5)
        controller.stop()
        bodies.gate.set()
        restart.join(5)
        _assert_stopped(controller)
        assert controller.character.name == "Mickey"  # the switch itself is kept
        records = controller.log_records()
        if records:  # a session that did start ends by the stop, after one tick at most
            end = records[-1]
            assert end["type"] == "session_end" and end["reason"] == "panel_stop"
            assert end["ticks"] <= 1
        body = bodies.bodies[-1]
        assert body.wheels.command.is_stopped and body.lights.state.is_off
    finally:
        bodies.gate.set()
        controller.shutdown()


def test_the_page_shows_a_stop_that_came_during_a_restart() -> None:
    bodies = _GatedBodies(gate_make=True)
    wall = ManualTime()
    controller = PanelController(
        "exuberant", make_body=bodies, seed=2, clock_factory=clocks_on(wall)
    )
    controller.start()
    try:
        with SteppedClient(create_app(controller), wall) as client, connect(client) as ws:
            ws.until(lambda s: s["status"] == "running")
            ws.send(type="start")
            assert bodies.entered.wait(5)
            assert client.post("/api/stop").json()["type"] == "ok"
            bodies.gate.set()
            s = ws.until(lambda s: s["status"] == "ended")
            assert s["end_reason"] == "panel_stop" and s["wheels"] == [0.0, 0.0, 0.0]
            _assert_stopped(controller)
            ws.send(type="start")  # a start after the stop runs as usual
            ws.until(lambda s: s["status"] == "running")
    finally:
        bodies.gate.set()
        controller.shutdown()


_UPLOAD = resources.files("yolo_robot.characters") / "data" / "aloof.toml"


class _SlowToReleaseSim(SimBody):
    """The simulator, but releasing it takes 2 ms, as a real robot's pins and files do."""

    def close(self) -> None:
        time.sleep(0.002)
        super().close()


def test_stop_wins_against_restarts_at_random_moments() -> None:
    """Many restarts of every kind; each stop lands at a random moment of one.

    The stop is sent once the restart has begun (the old session is no longer running,
    or a new one already is), then after a random delay of 0-6 ms: in the join, while the
    body is made, while the thread starts, or after the new session runs. None may leave
    a session running.
    """
    controller = PanelController(
        "exuberant", make_body=lambda: _SlowToReleaseSim(SimWorld()), adjustable_time=True, seed=3
    )
    rng = random.Random(12)
    upload = _UPLOAD.read_text(encoding="utf-8")
    restarts: list[Callable[[], object]] = [
        controller.start,
        lambda: controller.choose_character(rng.choice(["exuberant", "mickey"])),
        lambda: controller.upload_character(upload, "aloof.toml"),
        lambda: controller.set_study(StudyCodes("P07", rng.choice(["A", "B"]))),
    ]
    try:
        for i in range(80):
            controller.start()
            assert controller.running
            generation = controller.snapshot()["generation"]
            starter = _in_thread(restarts[i % len(restarts)])
            deadline = time.monotonic() + 5
            while controller.running and controller.snapshot()["generation"] == generation:
                assert time.monotonic() < deadline, "the restart did not begin"
                time.sleep(0.0002)
            time.sleep(rng.uniform(0.0, 0.006))
            controller.stop()
            starter.join(10)
            assert not starter.is_alive()
            _assert_stopped(controller)
    finally:
        controller.shutdown()


def test_a_tick_nobody_reads_spells_no_json_frame(monkeypatch: pytest.MonkeyPatch) -> None:
    """50 frames a second were built for a page that was not open (half a tick's CPU)."""
    from yolo_robot.web.snapshot import Snapshot

    spelled: list[int] = []
    to_json = Snapshot.to_json
    monkeypatch.setattr(
        Snapshot, "to_json", lambda self: spelled.append(self.ticks) or to_json(self)
    )
    wall = ManualTime()
    controller = PanelController("exuberant", seed=1, wall=wall)
    controller.start()
    try:
        run_for(controller, wall, 0.1)
        seq, before = controller.snapshot_seq, len(spelled)
        status = controller.state().status
        run_for(controller, wall, 0.5)
        assert controller.snapshot_seq == seq + 25  # one state a tick
        assert controller.state().status is status  # nothing in it changed: not rebuilt
        assert len(spelled) == before  # 25 ticks, nobody read: no frame
        snap = controller.snapshot()
        assert len(spelled) == before + 1 and snap["ticks"] == spelled[-1] >= 25
        assert snap["status"] == "running" and snap["seq"] == seq + 25
        controller.set_speed(2.0)  # a change is in the very next state
        assert controller.state().status == replace(status, speed=2.0)
        assert controller.snapshot()["speed"] == 2.0
    finally:
        controller.stop()
        assert controller.wait_ended(5)
    ended = controller.snapshot()
    assert ended["status"] == "ended" and controller.snapshot() is ended  # spelled once
