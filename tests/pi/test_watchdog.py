"""The wheel watchdog stops the wheels when the control loop stalls, and only then."""

from __future__ import annotations

import threading
import time
from typing import Any

from yolo_robot.body.fake import FakeWheels
from yolo_robot.body.pi import PiBody
from yolo_robot.body.pi.fakes import motor_duties_zero, motor_pins_zero
from yolo_robot.body.watchdog import WatchdogWheels
from yolo_robot.kinematics import STOP, wheel_command

GO = wheel_command(1, 0, 50)


def test_stall_stops_the_wheels(clock: Any) -> None:
    inner = FakeWheels()
    dog = WatchdogWheels(inner, 0.2, clock=clock)
    dog.drive(GO)
    for _ in range(50):  # a healthy 50 Hz loop never trips it
        clock.now += 0.02
        dog.drive(GO)
        assert not dog.check()
    clock.now += 0.2
    assert not dog.check()  # exactly the timeout: still fine
    clock.now += 0.001
    assert dog.check()
    assert inner.command == STOP and dog.trips == 1
    (fault,) = dog.take_faults()  # on the session's record at its next tick
    assert (fault.kind, fault.device) == ("device_error", "wheels")
    assert fault.detail["error"] == "stopped by the watchdog: no drive for 201 ms"
    assert dog.take_faults() == []
    clock.now += 1.0
    assert not dog.check()  # already stopped: nothing more to do
    dog.drive(GO)  # the loop is back
    assert inner.command == GO


def test_stopped_wheels_are_left_alone(clock: Any) -> None:
    inner = FakeWheels()
    dog = WatchdogWheels(inner, 0.2, clock=clock)
    dog.drive(STOP)
    clock.now += 10
    assert not dog.check() and inner.history == [STOP]


def test_a_loop_inside_drive_is_never_waited_for(clock: Any) -> None:
    inner = FakeWheels()
    dog = WatchdogWheels(inner, 0.2, clock=clock)
    dog.drive(GO)
    clock.now += 1.0
    with dog._lock:  # the control loop holds the lock (it is mid-drive)
        result: list[bool] = []
        t = threading.Thread(target=lambda: result.append(dog.check()))
        t.start()
        t.join(timeout=1.0)
        assert result == [False]  # returned at once, without blocking


def test_the_thread_stops_a_stalled_real_body(body: PiBody, factory: Any) -> None:
    """With the real clock: drive, then stop ticking; the pins go to 0 by themselves."""
    dog = WatchdogWheels(body.gpio_wheels, 0.05)  # type: ignore[arg-type]
    dog.start()
    try:
        dog.drive(GO)
        assert not motor_pins_zero(factory)
        deadline = time.monotonic() + 2.0
        while not motor_duties_zero(factory) and time.monotonic() < deadline:
            time.sleep(0.01)
        assert motor_duties_zero(factory) and dog.trips == 1
    finally:
        dog.close()


def test_body_wheels_are_watched(body: PiBody) -> None:
    assert isinstance(body.wheels, WatchdogWheels)
    assert body.wheels.timeout == 0.2


def test_stop_gets_through_while_another_thread_holds_the_lock() -> None:
    import threading

    from yolo_robot.body.fake import FakeWheels
    from yolo_robot.body.watchdog import WatchdogWheels
    from yolo_robot.kinematics import wheel_command

    inner = FakeWheels()
    wd = WatchdogWheels(inner)
    wd.drive(wheel_command(1, 0, 90))
    held = threading.Event()
    release = threading.Event()

    def stuck_in_drive() -> None:
        with wd._lock:
            held.set()
            release.wait(5)

    t = threading.Thread(target=stuck_in_drive)
    t.start()
    held.wait(5)
    wd.stop()
    assert inner.command.is_stopped
    release.set()
    t.join()
