"""AdjustableClock: the panel's speed and pause must never make session time jump."""

from __future__ import annotations

import threading
import time

import pytest

from yolo_robot.clock import AdjustableClock


def test_speed_change_keeps_time_continuous() -> None:
    clock = AdjustableClock(1.0)
    clock.start()
    time.sleep(0.05)
    before = clock.now()
    clock.set_speed(10.0)
    after = clock.now()
    assert after == pytest.approx(before, abs=0.01)
    time.sleep(0.05)
    assert clock.now() - after == pytest.approx(0.5, abs=0.15)


def test_pause_freezes_time_and_resume_continues() -> None:
    clock = AdjustableClock(2.0)
    clock.start()
    time.sleep(0.02)
    clock.pause()
    frozen = clock.now()
    time.sleep(0.05)
    assert clock.now() == frozen
    assert clock.paused
    clock.resume()
    time.sleep(0.02)
    assert clock.now() > frozen


def test_wait_until_blocks_while_paused_and_interrupt_releases_it() -> None:
    clock = AdjustableClock(paused=True)
    clock.start()
    done = threading.Event()

    def wait() -> None:
        clock.wait_until(0.01)
        done.set()

    t = threading.Thread(target=wait)
    t.start()
    assert not done.wait(0.1), "a paused clock must hold the loop"
    clock.interrupt()
    assert done.wait(1.0), "interrupt must let the waiting loop go"
    t.join()


def test_wait_until_honours_speed() -> None:
    clock = AdjustableClock(10.0)
    clock.start()
    t0 = time.monotonic()
    late = clock.wait_until(1.0)
    assert time.monotonic() - t0 == pytest.approx(0.1, abs=0.05)
    assert 0 <= late < 0.05


@pytest.mark.parametrize("bad", [0, -1, float("inf"), float("nan")])
def test_rejects_absurd_speeds(bad: float) -> None:
    with pytest.raises(ValueError):
        AdjustableClock(bad)
    with pytest.raises(ValueError):
        AdjustableClock().set_speed(bad)
