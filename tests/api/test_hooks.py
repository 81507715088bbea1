"""Event hooks for study scripts: touch start/end, shape, phase, behaviour start/end."""

from __future__ import annotations

import random
from collections import Counter

import pytest

from yolo_robot import HOOK_EVENTS, HookEvent, Hooks, find_character, find_scenario, simulate
from yolo_robot.behaviors import Behavior
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog


def test_every_event_type_reaches_its_hooks_in_order() -> None:
    hooks = Hooks(strict=True)
    seen: list[tuple[str, float]] = []
    behaviors: list[Behavior] = []

    for kind in ("touch_start", "touch_end", "shape", "phase", "behavior_start", "behavior_end"):
        hooks.on(kind, lambda e: seen.append((e.type, e.t)))

    @hooks.behavior_start
    def started(event: HookEvent) -> None:
        assert event.session is not None
        behaviors.append(event.behavior)

    ran = simulate(find_character("mickey"), "football", seed=1, hooks=hooks)
    logged = [
        (r["type"], r["t"])
        for r in ran.session.log.records
        if r["type"]
        in ("touch_start", "touch_end", "shape", "phase", "behavior_start", "behavior_end")
    ]
    assert seen == logged  # every one, in the order they were logged, at their times
    kinds = Counter(k for k, _ in seen)
    holds = sum(1 for a in find_scenario("football").actions if a.do == "hold")
    assert kinds["touch_start"] == kinds["touch_end"] == holds
    assert kinds["phase"] == 3 and kinds["shape"] >= holds
    assert kinds["behavior_start"] == kinds["behavior_end"] == len(behaviors)
    assert all(isinstance(b, Behavior) for b in behaviors)


def test_hook_fields_read_like_the_log() -> None:
    hooks = Hooks(strict=True)
    phases: list[str] = []
    durations: list[float] = []
    hooks.phase_change(lambda e: phases.append(e["phase"]))
    hooks.touch_end(lambda e: durations.append(e["duration"]))
    hooks.on("shape")(lambda e: None)  # the decorator form
    simulate(find_character("exuberant"), "football", seed=1, hooks=hooks)
    assert phases == ["rising_action", "climax", "falling_action"]
    assert durations and all(d > 1.0 for d in durations)


def test_a_failing_hook_is_logged_and_the_story_goes_on(
    capsys: pytest.CaptureFixture[str],
) -> None:
    hooks = Hooks()

    @hooks.touch_start
    def broken(event: HookEvent) -> None:
        raise RuntimeError("study script bug")

    ran = simulate(find_character("mickey"), "football", seed=1, hooks=hooks)
    assert ran.result.reason == "story_end"
    errors = [r for r in ran.session.log.records if r["type"] == "error"]
    assert errors and errors[0]["where"] == "hook" and "study script bug" in errors[0]["message"]
    assert "study script bug" in capsys.readouterr().err


def test_a_strict_hook_stops_the_session_safely() -> None:
    hooks = Hooks(strict=True)

    @hooks.phase_change
    def stop(event: HookEvent) -> None:
        if event["phase"] == "climax":
            raise KeyError("stop here")

    from yolo_robot.body.sim import SimBody, SimWorld
    from yolo_robot.session import Session

    world = SimWorld(find_scenario("football").child_actions(random.Random(1)))
    session = Session(
        find_character("mickey"),
        SimBody(world),
        clock=VirtualClock(),
        log=SessionLog(None),
        seed=1,
        hooks=hooks,
    )
    with pytest.raises(KeyError):
        session.run()
    assert world.light.is_off and world.command.is_stopped
    assert session.log.records[-1]["type"] == "session_end"


def test_unknown_event_types_are_refused() -> None:
    with pytest.raises(ValueError, match="touch_start"):
        Hooks().on("touched", lambda e: None)
    assert "behavior_end" in HOOK_EVENTS


def test_original_scripts_get_hooks_through_the_agent(monkeypatch: pytest.MonkeyPatch) -> None:
    from yolo_robot.compat import Agent

    for k, v in {
        "YOLO_ROBOT_BODY": "sim",
        "YOLO_ROBOT_CLOCK": "virtual",
        "YOLO_ROBOT_SEED": "1",
        "YOLO_ROBOT_QUIET": "1",
    }.items():
        monkeypatch.setenv(k, v)
    agent = Agent("YOLO")
    touches: list[float] = []
    agent.hooks.touch_start(lambda e: touches.append(e.t))
    agent.interact(generalProfile="NEUTRAL")
    assert touches and touches[0] == pytest.approx(1.0, abs=0.05)


def test_each_start_hook_gets_its_own_behaviour_when_two_start_in_one_tick() -> None:
    from yolo_robot import Blink, Session
    from yolo_robot.body.fake import FakeBody

    hooks = Hooks(strict=True)
    got: list[tuple[str, str | None]] = []
    hooks.behavior_start(lambda e: got.append((e.fields["name"], e.behavior and e.behavior.name)))
    body = FakeBody()
    session = Session(
        find_character("exuberant"),
        body,
        clock=VirtualClock(),
        log=SessionLog(None),
        seed=1,
        hooks=hooks,
        max_seconds=1.0,
    )
    wink = Blink("instant", "green", name="wink")

    def at_half_second(s: Session, decision: object) -> None:
        if s.now == 0.48:  # in the next tick: a manual trigger, then the touch
            s.planner.play(0.5, wink)
            body.touch.touched = True

    session.tick_listeners.append(at_half_second)
    session.run()
    assert got[:2] == [("wink", "wink"), ("puppeteer", "puppeteer")]
