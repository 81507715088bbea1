"""The page's hand on one simulated session, on a virtual clock (no server, no waiting)."""

from __future__ import annotations

import pytest

from yolo_robot.body.fake import FakeBody
from yolo_robot.body.sim import COUNTS_PER_METRE
from yolo_robot.characters import find_character
from yolo_robot.errors import PanelError
from yolo_robot.launch import SessionSpec, build_session
from yolo_robot.session import Session
from yolo_robot.web.hand import MAX_MOVE_COUNTS, SimulatedHand


def _session() -> Session:
    return build_session(SessionSpec(find_character("exuberant"), seed=2, max_seconds=2.0))


def test_a_hold_and_moves_reach_the_world_at_the_loops_next_tick() -> None:
    session = _session()
    world = session.body.world  # type: ignore[attr-defined]
    hand = SimulatedHand(session, world, lambda: True)
    with pytest.raises(PanelError, match="hold the robot before moving it"):
        hand.move(10.0, 0.0)
    hand.hold()
    hand.move(400.0, -200.0)
    assert hand.held and not world.touched and world.x == 0.0  # queued, not done yet
    seen: list[tuple[bool, float, float]] = []
    session.tick_listeners.append(lambda s, d: seen.append((world.touched, world.x, world.y)))
    session.max_seconds = 0.04
    session.run()
    assert seen[0] == (True, 400 / COUNTS_PER_METRE, -200 / COUNTS_PER_METRE)
    assert [e["type"] for e in session.log.records].count("touch_start") == 1


def test_a_release_lets_go_and_a_new_hand_starts_unheld() -> None:
    session = _session()
    hand = SimulatedHand(session, session.body.world, lambda: True)  # type: ignore[attr-defined]
    hand.hold()
    hand.release()
    assert not hand.held
    with pytest.raises(PanelError, match="hold the robot"):
        hand.move(1.0, 1.0)
    assert not SimulatedHand(session, None, lambda: True).held


def test_the_hand_refuses_what_it_cannot_do() -> None:
    session = _session()
    ended = SimulatedHand(session, session.body.world, lambda: False)  # type: ignore[attr-defined]
    with pytest.raises(PanelError, match="no session is running"):
        ended.hold()
    real = SimulatedHand(
        build_session(SessionSpec(find_character("mickey"), body=FakeBody())), None, lambda: True
    )
    with pytest.raises(PanelError, match="this is a real robot"):
        real.hold()
    live = SimulatedHand(session, session.body.world, lambda: True)  # type: ignore[attr-defined]
    live.hold()
    for dx, dy in ((MAX_MOVE_COUNTS + 1, 0.0), (0.0, float("nan")), (float("inf"), 0.0)):
        with pytest.raises(PanelError, match="at most 2000 counts"):
            live.move(dx, dy)
    live.move(MAX_MOVE_COUNTS, -MAX_MOVE_COUNTS)  # the largest allowed


def test_a_page_that_goes_away_lets_go_of_its_own_hold_only() -> None:
    """Two pages on one robot: the hand knows whose hold it is (the app keeps no copy)."""
    session = _session()
    world = session.body.world  # type: ignore[attr-defined]
    hand = SimulatedHand(session, world, lambda: True)
    first, second = object(), object()
    hand.hold(first)
    hand.let_go(second)  # not its hold: nothing happens
    assert hand.held and hand.holder is first
    hand.hold(second)  # the other page takes it
    hand.let_go(first)
    assert hand.held and hand.holder is second
    hand.let_go(second)
    assert not hand.held and hand.holder is None
    hand.let_go(second)  # already let go: nothing queued
    session.max_seconds = 0.02
    session.run()
    assert not world.touched  # the last page's let_go reached the world as a release
