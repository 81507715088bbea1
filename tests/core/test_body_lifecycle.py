"""Every body part opens and closes; a body opens all or none, and is a context manager."""

from __future__ import annotations

import pytest

from yolo_robot.body.base import Body, Device
from yolo_robot.body.fake import FakeBody, FakeLights, FakeOptical, FakeTouch, FakeWheels
from yolo_robot.body.watchdog import WatchdogWheels
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import wheel_command


class Recording:
    """Mixin: writes "open name" / "close name" to a shared list; may fail to open."""

    def __init__(self, log: list[str], name: str, fail: bool = False) -> None:
        super().__init__()
        self.log, self.name, self.fail = log, name, fail

    def open(self) -> None:
        if self.fail:
            raise HardwareError(f"{self.name}: not connected")
        self.log.append(f"open {self.name}")

    def close(self) -> None:
        self.log.append(f"close {self.name}")


class Touch(Recording, FakeTouch):
    pass


class Optical(Recording, FakeOptical):
    pass


class Wheels(Recording, FakeWheels):
    pass


class Lights(Recording, FakeLights):
    pass


def body(log: list[str], *failing: str) -> Body:
    return Body(
        touch=Touch(log, "touch", "touch" in failing),
        optical=Optical(log, "optical", "optical" in failing),
        wheels=Wheels(log, "wheels", "wheels" in failing),
        lights=Lights(log, "lights", "lights" in failing),
    )


def test_a_body_in_a_with_block_opens_every_part_and_closes_them_in_reverse() -> None:
    log: list[str] = []
    b = body(log)
    with b:
        assert log == ["open touch", "open wheels", "open lights", "open optical"]
        b.wheels.drive(wheel_command(0, 1, 50))
    assert log[4:] == ["close optical", "close lights", "close wheels", "close touch"]
    assert b.wheels.command.is_stopped  # type: ignore[attr-defined]  # stopped before closing


def test_a_part_that_fails_releases_the_others_and_every_problem_is_named() -> None:
    log: list[str] = []
    b = body(log, "wheels", "lights")
    with pytest.raises(HardwareError) as err:
        b.open()
    assert "wheels: not connected" in str(err.value) and "lights: not connected" in str(err.value)
    assert log == ["open touch", "open optical", "close optical", "close touch"]
    log.clear()
    b.close()  # nothing was left open
    assert log == []


def test_an_exception_in_the_block_still_stops_and_closes() -> None:
    log: list[str] = []
    with pytest.raises(RuntimeError), body(log):
        raise RuntimeError("a behaviour failed")
    assert log[-1] == "close touch"


def test_the_watchdog_forwards_open_and_close_to_the_wheels_it_guards() -> None:
    log: list[str] = []
    inner = Wheels(log, "gpio")
    dog = WatchdogWheels(inner, 0.05)
    dog.open()
    assert log == ["open gpio"] and dog._thread is not None
    dog.close()
    assert log == ["open gpio", "close gpio"] and dog._thread is None


def test_every_device_and_the_simple_bodies_have_the_lifecycle() -> None:
    fake = FakeBody()
    for device in fake.devices:
        assert isinstance(device, Device)
    with fake:
        pass  # the fakes claim nothing, and say so by inheriting the no-ops
