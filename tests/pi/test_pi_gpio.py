"""Touch and wheels on gpiozero mock pins: the pins show exactly what the kinematics says."""

from __future__ import annotations

import math
from typing import Any

import pytest

pytest.importorskip("gpiozero", reason="pip install 'yolo-robot[pi]'")

from gpiozero import DigitalOutputDevice

from tests.pi.conftest import Clock
from tests.pi.wheel_checks import ReversalWatcher
from yolo_robot.behaviors.base import StartContext
from yolo_robot.behaviors.motion import Move
from yolo_robot.body.config import RobotConfig, TouchConfig, WheelsConfig, parse_config
from yolo_robot.body.pi import GpioTouch, GpioWheels, PiBody
from yolo_robot.body.pi.fakes import mock_wheel_pins, motor_duties_zero, motor_pins_zero
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import STOP, WheelCommand, wheel_command

# The movement paths of spec §3, written out here independently of the behaviours module.
PATHS: dict[str, list[tuple[float, float]]] = {
    "straight": [(1, 0)],
    "spikes": [(1, 1), (1, -1)],
    "rect": [(1, 0), (0, 1), (1, 0), (0, -1)],
    "forward_and_back": [(1, 0), (-1, 0)],
    "circle": [(math.cos(2 * math.pi * i / 24), math.sin(2 * math.pi * i / 24)) for i in range(24)],
    "loops": [
        (20 * math.cos(2 * math.pi * i / 24) - 16, 20 * math.sin(2 * math.pi * i / 24))
        for i in range(24)
    ],
    "curved": [(3.33, 20 * math.sin(2 * math.pi * i / 24)) for i in range(48)],
}


def expected(cmd: WheelCommand) -> list[tuple[float, bool]]:
    return [(cmd.duties[i], cmd.forward[i]) for i in range(3)]


def same(pins: list[tuple[float, bool]], want: list[tuple[float, bool]]) -> bool:
    """Duties equal (to float rounding), direction pins exactly equal."""
    return all(
        abs(pd - wd) < 1e-9 and ph == wh for (pd, ph), (wd, wh) in zip(pins, want, strict=True)
    )


def vector_at(path: list[tuple[float, float]], direction: str, t: float, d: float) -> Any:
    rep, within = divmod(t, d)
    reverse = direction == "reverse" or (direction == "alternating" and int(rep) % 2 == 1)
    steps = [(-x, -y) for x, y in reversed(path)] if reverse else path
    return steps[min(int(within / (d / len(steps))), len(steps) - 1)]


@pytest.mark.parametrize("shape", sorted(PATHS))
@pytest.mark.parametrize("direction", ["forward", "reverse", "alternating"])
def test_each_movement_reaches_the_pins_exactly(
    body: PiBody, factory: Any, clock: Clock, shape: str, direction: str
) -> None:
    """A real Move, sampled at 50 Hz and converted as the session does, drives the pins;
    they must show the spec's path (written out above) in the right direction."""
    speed, d = 70.0, 1.5
    move = Move(shape, speed, direction, repetitions=2, seconds=d)
    ctx = StartContext()
    watch = ReversalWatcher(factory)
    for n in range(int(2 * d * 50)):
        t = clock.now = n / 50
        m = move.sample(t, ctx).motion
        body.wheels.drive(wheel_command(m.x, m.y, m.speed))  # what Session.step does
        x, y = vector_at(PATHS[shape], direction, t, d)
        # The pins show the spec's path, except a wheel waiting (off) to reverse.
        watch.tick(t, wheel_command(x, y, speed))
    assert move.sample(2 * d, ctx).motion.is_still
    body.wheels.stop()
    assert motor_duties_zero(factory)
    body.close()
    assert motor_pins_zero(factory)


def test_duty_and_frequency(body: PiBody, factory: Any) -> None:
    cmd = wheel_command(1.0, 0.0, 90.0)
    body.wheels.drive(cmd)
    # x = 1: F = (-0.577, 0, 0.577) → wheels 1 and 3 at 90 %, opposite directions.
    assert same(mock_wheel_pins(factory), [(0.9, False), (0.0, False), (0.9, True)])
    assert all(factory.pin(p).frequency == 20 for p in (19, 17, 20))  # type: ignore[attr-defined]


def test_speed_over_90_is_clipped(body: PiBody, factory: Any) -> None:
    body.wheels.drive(wheel_command(0.0, 1.0, 180.0))
    assert max(duty for duty, _ in mock_wheel_pins(factory)) == pytest.approx(0.9)


def test_reverse_flips_one_direction_pin(factory: Any) -> None:
    cfg = WheelsConfig(reverse=(False, True, False))
    wheels = GpioWheels(cfg, pin_factory=factory)
    wheels.open()
    cmd = WheelCommand((0.5, 0.5, 0.5), (True, True, True))
    wheels.drive(cmd)
    assert [high for _, high in mock_wheel_pins(factory, cfg)] == [True, False, True]
    wheels.close()
    assert motor_pins_zero(factory, cfg)


def test_wheels_do_nothing_before_open_and_after_close(factory: Any) -> None:
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory)
    wheels.drive(wheel_command(1, 0, 50))  # not open: no pins claimed, no error
    wheels.stop()
    wheels.open()
    wheels.close()
    wheels.drive(wheel_command(1, 0, 50))
    assert motor_pins_zero(factory)


def test_touch_pin_low_is_touched(body: PiBody, factory: Any) -> None:
    pin = factory.pin(16)  # type: ignore[attr-defined]
    assert not body.touch.is_touched()  # pulled up: idle
    pin.drive_low()
    assert body.touch.is_touched()
    pin.drive_high()
    assert not body.touch.is_touched()


def test_touch_active_high_without_pull(factory: Any) -> None:
    touch = GpioTouch(TouchConfig(pin=5, active_low=False, pull="none"), pin_factory=factory)
    touch.open()
    factory.pin(5).drive_high()  # type: ignore[attr-defined]
    assert touch.is_touched()
    touch.close()
    assert not touch.is_touched()


def test_safe_stop_zeroes_every_motor_pin(body: PiBody, factory: Any) -> None:
    body.wheels.drive(wheel_command(1, 1, 80))
    body.safe_stop()
    assert motor_duties_zero(factory)  # off at once; the direction pins go low at close
    assert body.lights.values == (0, 0, 0, 0)  # type: ignore[attr-defined]
    body.close()
    assert motor_pins_zero(factory)


def test_a_pin_that_cannot_be_claimed_is_a_hardware_error(factory: Any) -> None:
    squatter = DigitalOutputDevice(26, pin_factory=factory)  # someone else holds GPIO 26
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory)
    with pytest.raises(HardwareError, match="wheels on GPIO"):
        wheels.open()
    assert not wheels.is_open
    squatter.close()


def test_config_pins_are_used(factory: Any) -> None:
    cfg = parse_config({"wheels": {"pwm_pins": [5, 6, 13], "direction_pins": [22, 23, 24]}})
    wheels = GpioWheels(cfg.wheels, pin_factory=factory)
    wheels.open()
    cmd = wheel_command(0.3, -0.7, 55)
    wheels.drive(cmd)
    assert same(mock_wheel_pins(factory, cfg.wheels), expected(cmd))
    wheels.drive(STOP)
    assert motor_duties_zero(factory, cfg.wheels)
    wheels.close()
    assert motor_pins_zero(factory, cfg.wheels)
    wheels.close()
    assert RobotConfig().wheels != cfg.wheels


def test_an_unchanged_command_writes_no_pin(factory: Any) -> None:
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory)
    wheels.open()
    cmd = wheel_command(1, 0, 90)
    wheels.drive(cmd)
    pin = factory.pin(19)
    pin.state = 0.123  # anything written now would overwrite this
    wheels.drive(cmd)
    assert pin.state == 0.123
    wheels.drive(wheel_command(0, 1, 60))
    assert pin.state != 0.123
    wheels.close()


def test_a_reversing_wheel_is_off_for_a_pwm_period_before_its_direction_flips(
    factory: Any, clock: Clock
) -> None:
    """Forward at 80 %, then backward at once: duty 0 first, the flip a period later."""
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory, clock=clock)
    wheels.open()
    watch = ReversalWatcher(factory)
    fwd = WheelCommand((0.8, 0.8, 0.8), (True, True, True))
    back = WheelCommand((0.8, 0.8, 0.8), (False, False, False))
    log: list[list[tuple[float, bool]]] = []
    for n, cmd in enumerate([fwd] * 5 + [back] * 6 + [fwd] * 6):
        clock.now = n / 50
        wheels.drive(cmd)
        watch.tick(clock.now, cmd)
        log.append(mock_wheel_pins(factory))
    on_f, on_b, off_f, off_b = (0.8, True), (0.8, False), (0.0, True), (0.0, False)
    # t = 0.10: off, still forward; 0.12, 0.14 still off (0.04 s < 0.05 s); 0.16 backward.
    assert [p[0] for p in log] == [on_f] * 5 + [off_f] * 3 + [on_b] * 3 + [off_b] * 3 + [on_f] * 3
    assert watch.flips == 6 and watch.held_ticks == 18
    wheels.close()
    assert motor_pins_zero(factory)


def test_a_stop_never_flips_a_direction_pin_while_the_last_cycle_may_run(
    factory: Any, clock: Clock
) -> None:
    wheels = GpioWheels(WheelsConfig(), pin_factory=factory, clock=clock)
    wheels.open()
    wheels.drive(WheelCommand((0.6, 0.6, 0.6), (True, True, True)))
    wheels.stop()
    assert mock_wheel_pins(factory) == [(0.0, True)] * 3  # off; direction untouched
    clock.now = 0.02
    wheels.drive(WheelCommand((0.6, 0.6, 0.6), (False, False, False)))
    assert mock_wheel_pins(factory) == [(0.0, True)] * 3  # 20 ms after the stop: still waits
    clock.now = 0.06
    wheels.drive(WheelCommand((0.6, 0.6, 0.6), (False, False, False)))
    assert mock_wheel_pins(factory) == [(0.6, False)] * 3
    wheels.close()
    assert motor_pins_zero(factory)
