"""After every way out the six motor lines are inputs with their pull-down on, never floating.

gpiozero's own ``close`` makes a pin a floating input; a floating motor-driver input may
read high. Checked on gpiozero's mock pins: pull, function and level of the very pin
objects that drove the motors, after each way out, and again after gpiozero's exit-time
close of the whole factory.
"""

from __future__ import annotations

import argparse
from typing import Any

import pytest

from yolo_robot.apps.robot_cli import cmd_stop_motors
from yolo_robot.body.config import WheelsConfig
from yolo_robot.body.pi import GpioWheels, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels
from yolo_robot.characters import find_character
from yolo_robot.clock import VirtualClock
from yolo_robot.kinematics import WheelCommand
from yolo_robot.log import SessionLog
from yolo_robot.session import Session

MOTOR_PINS = (*WheelsConfig().pwm_pins, *WheelsConfig().direction_pins)


def motor_pins(factory: Any) -> dict[int, Any]:
    return {n: factory.pin(n) for n in MOTOR_PINS}


def assert_parked(pins: dict[int, Any]) -> None:
    for n, pin in pins.items():
        assert (pin.function, pin.pull, pin.state) == ("input", "down", 0), n


def test_closing_the_wheels_parks_every_motor_line(factory: Any) -> None:
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory)
    wheels.open()
    wheels.drive(WheelCommand((0.7, 0.3, 0.9), (True, True, False)))
    pins = motor_pins(factory)
    assert pins[19].function == "output" and pins[19].state == 0.7
    wheels.close()
    assert_parked(pins)
    factory.close()  # what gpiozero's atexit does: it must not float them again
    assert_parked(pins)


def test_a_session_that_ends_any_way_parks_them(factory: Any, tree: FakeDeviceTree) -> None:
    body = build_pi_body(
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7, 4),
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    seen: dict[int, Any] = {}

    def boom(s: Session, d: Any) -> None:
        if not seen:
            seen.update(motor_pins(factory))
        if s.now >= 0.5:
            raise RuntimeError("a behaviour crashed")

    session = Session(
        log=SessionLog(None),
        character=find_character("exuberant"),
        body=body,
        clock=VirtualClock(),
        seed=1,
        tick_listeners=[boom],
    )
    with pytest.raises(RuntimeError):
        session.run()
    assert_parked(seen)


def test_stop_motors_parks_them(factory: Any) -> None:
    pins = motor_pins(factory)  # a dead robot process left them as outputs, some high
    for n in MOTOR_PINS:
        pins[n].function = "output"
        pins[n].state = 1
    args = argparse.Namespace(config=None)
    assert cmd_stop_motors(args, pin_factory=factory, pixels_factory=lambda c: FakePixels(7)) == 0
    assert_parked(pins)
