"""The Pi body as a whole: open/close, failures, detection, and the import rule."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from gpiozero import DigitalOutputDevice

from yolo_robot.body.config import LightsConfig, RobotConfig
from yolo_robot.body.pi import PiBody, build_pi_body, detect
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels, motor_pins_zero
from yolo_robot.color import Color, LightState
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import wheel_command


def test_close_stops_motors_blanks_lights_releases_pins(
    body: PiBody, factory: Any, pixels: list[FakePixels]
) -> None:
    body.wheels.drive(wheel_command(0, 1, 90))
    body.lights.show(LightState(Color(1, 0, 0), 255))
    body.close()
    assert motor_pins_zero(factory)
    assert pixels[0].pixels[0] == (0, 0, 0, 0) and pixels[0].deinited
    DigitalOutputDevice(19, pin_factory=factory).close()  # the pin is free again
    assert not body.optical.available


def test_a_failing_part_releases_the_others(factory: Any, tree: FakeDeviceTree) -> None:
    def broken(cfg: LightsConfig) -> FakePixels:
        raise RuntimeError("ws2811_init failed with code -5 (mmap() failed)")

    b = build_pi_body(
        RobotConfig(lights=LightsConfig(required=True)),
        pin_factory=factory,
        pixels_factory=broken,
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    with pytest.raises(HardwareError, match="cannot start the robot's hardware") as info:
        b.open()
    assert "lights on GPIO 12" in str(info.value)
    DigitalOutputDevice(16, pin_factory=factory).close()  # touch pin was released
    DigitalOutputDevice(19, pin_factory=factory).close()  # wheel pins too


def test_lights_that_fail_do_not_stop_the_robot_unless_required(
    factory: Any, tree: FakeDeviceTree, caplog: pytest.LogCaptureFixture
) -> None:
    def broken(cfg: LightsConfig) -> FakePixels:
        raise RuntimeError("ws2811_init failed with code -5 (mmap() failed)")

    b = build_pi_body(
        RobotConfig(),
        pin_factory=factory,
        pixels_factory=broken,
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    with caplog.at_level("WARNING"):
        b.open()  # no error: the robot runs dark
    warned = [r for r in caplog.records if r.levelname == "WARNING"]
    assert any("lights on GPIO 12" in r.getMessage() and "without lights" in r.getMessage()
               for r in warned)  # fmt: skip
    b.lights.show(LightState(Color(1, 0, 0), 255))  # nothing to light, no error
    b.wheels.drive(wheel_command(0, 1, 90))
    assert factory.pin(19).state > 0 or factory.pin(17).state > 0  # the wheels do run
    b.close()
    assert motor_pins_zero(factory)


def test_nothing_is_claimed_before_open(factory: Any) -> None:
    b = build_pi_body(pin_factory=factory)
    DigitalOutputDevice(19, pin_factory=factory).close()
    b.safe_stop()  # safe on an unopened body
    b.close()


def test_importing_the_drivers_imports_no_hardware_library() -> None:
    code = (
        "import sys, yolo_robot.body.pi, yolo_robot.body.config, yolo_robot.body.watchdog;"
        "hw = ('gpiozero', 'evdev', 'neopixel', 'board', 'lgpio');"
        "bad = [m for m in hw if m in sys.modules];"
        "print(bad); sys.exit(1 if bad else 0)"
    )
    out = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def _root(tmp_path: Path, model: bytes | None, gpio: bool = True) -> Path:
    if model is not None:
        (tmp_path / "proc/device-tree").mkdir(parents=True)
        (tmp_path / "proc/device-tree/model").write_bytes(model)
    (tmp_path / "dev").mkdir()
    if gpio:
        (tmp_path / "dev/gpiochip0").touch()
    return tmp_path


def test_detect_a_pi(tmp_path: Path) -> None:
    d = detect(_root(tmp_path, b"Raspberry Pi 4 Model B Rev 1.4\x00"))
    assert d.ok and d.is_pi and d.model == "Raspberry Pi 4 Model B Rev 1.4"
    assert "ready" in d.summary()


def test_detect_not_a_pi(tmp_path: Path) -> None:
    d = detect(_root(tmp_path, None))
    assert not d.ok and "not a Raspberry Pi" in d.summary()
    assert not detect(_root(tmp_path / "x", b"Pine64 ROCKPro64\x00")).is_pi


def test_detect_a_pi_without_gpio(tmp_path: Path) -> None:
    d = detect(_root(tmp_path, b"Raspberry Pi 5 Model B Rev 1.0\x00", gpio=False))
    assert d.is_pi and not d.ok and "gpiochip" in d.summary()
