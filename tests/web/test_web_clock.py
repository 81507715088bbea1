"""AdjustableClock: the panel's speed and pause must never make session time jump.

The wall time is a ManualTime the tests step, so every figure is exact and no test
depends on how fast or loaded the machine is.
"""

from __future__ import annotations

import threading

import pytest

from yolo_robot.clock import AdjustableClock, ManualTime


def stepped(speed: float = 1.0, *, paused: bool = False) -> tuple[AdjustableClock, ManualTime]:
    wall = ManualTime()
    clock = AdjustableClock(speed, paused=paused, wall=wall)
    clock.start()
    return clock, wall


def test_speed_change_keeps_time_continuous() -> None:
    clock, wall = stepped(1.0)
    wall.advance(0.05)
    before = clock.now()
    clock.set_speed(10.0)
    assert clock.now() == before == pytest.approx(0.05)
    wall.advance(0.05)
    assert clock.now() - before == pytest.approx(0.5)


def test_pause_freezes_time_and_resume_continues() -> None:
    clock, wall = stepped(2.0)
    wall.advance(0.02)
    clock.pause()
    frozen = clock.now()
    wall.advance(5.0)
    assert clock.now() == frozen == pytest.approx(0.04)
    assert clock.paused
    clock.resume()
    wall.advance(0.02)
    assert clock.now() == pytest.approx(frozen + 0.04)


def _waiter(clock: AdjustableClock, t: float) -> tuple[threading.Thread, threading.Event]:
    done = threading.Event()

    def wait() -> None:
        clock.wait_until(t)
        done.set()

    thread = threading.Thread(target=wait)
    thread.start()
    return thread, done


def test_wait_until_blocks_while_paused_and_interrupt_releases_it() -> None:
    clock, wall = stepped(paused=True)
    thread, done = _waiter(clock, 0.01)
    wall.advance(10.0)
    assert not done.wait(0.05), "a paused clock must hold the loop"
    clock.interrupt()
    assert done.wait(5.0), "interrupt must let the waiting loop go"
    thread.join()


def test_wait_until_returns_when_the_wall_time_is_due_at_the_speed() -> None:
    clock, wall = stepped(10.0)
    thread, done = _waiter(clock, 1.0)
    wall.advance(0.099)  # 0.99 s of session time: not yet
    assert not done.wait(0.05)
    wall.advance(0.001)
    assert done.wait(5.0)
    thread.join()
    assert clock.wait_until(1.0) == 0.0  # on time: not late


@pytest.mark.parametrize("bad", [0, -1, float("inf"), float("nan")])
def test_rejects_absurd_speeds(bad: float) -> None:
    with pytest.raises(ValueError):
        AdjustableClock(bad)
    with pytest.raises(ValueError):
        AdjustableClock().set_speed(bad)


def test_manual_time_only_moves_forward() -> None:
    with pytest.raises(ValueError):
        ManualTime().advance(-1.0)
