"""``stop-motors`` stops the pins the robot really used: those it recorded claiming, else the
config's, else the ``[wheels]`` section of a damaged config, else the defaults; it says which.

A robot wired to GPIO 5/6/13 (speed) and 22/23/24 (direction), on gpiozero's mock pins, its
lines left driven high by a dead process, with a typo somewhere else in its config.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.robot_cli import cmd_stop_motors
from yolo_robot.apps.stop_motors import main as stop_motors_main
from yolo_robot.body.claimed import CLAIMED_FILE, read_claimed
from yolo_robot.body.config import LightsConfig, RobotConfig, WheelsConfig, load_config
from yolo_robot.body.pi import build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels
from yolo_robot.errors import HardwareError

WIRED = WheelsConfig(pwm_pins=(5, 6, 13), direction_pins=(22, 23, 24))
DEFAULT = WheelsConfig()

WHEELS = """\
[wheels]
pwm_pins = [5, 6, 13]
direction_pins = [22, 23, 24]
"""

#: A typo elsewhere: a misspelt key (the file is TOML, the config is not valid), and a
#: line that is not TOML at all (the file cannot be parsed as a whole).
TYPOS = {
    "misspelt key": "[touch]\npinn = 16\n\n" + WHEELS + '\n[optical]\ndevice = "mouse"\n',
    "not TOML": "[touch]\npin = 16\n\n" + WHEELS + '\n[optical]\ndevice = "mouse\n',
}


def driven_high(factory: Any, wheels: WheelsConfig) -> dict[int, Any]:
    """The motor lines as a dead robot process left them: outputs, high."""
    pins = {n: factory.pin(n) for n in (*wheels.pwm_pins, *wheels.direction_pins)}
    for pin in pins.values():
        pin.function = "output"
        pin.state = 1
    return pins


def parked(pins: dict[int, Any]) -> bool:
    return all((p.function, p.pull, p.state) == ("input", "down", 0) for p in pins.values())


def stop(factory: Any, config: Path | None, runtime: Path | None = None) -> int:
    args = argparse.Namespace(config=str(config) if config else None, runtime_dir=runtime)
    return cmd_stop_motors(args, pin_factory=factory, pixels_factory=lambda c: FakePixels(7))


@pytest.mark.parametrize("typo", sorted(TYPOS))
def test_a_typo_elsewhere_still_stops_the_wired_pins(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str], typo: str
) -> None:
    config = tmp_path / "robot.toml"
    config.write_text(TYPOS[typo], encoding="utf-8")
    wired = driven_high(factory, WIRED)
    assert stop(factory, config) == 1  # stopped, but from a damaged file: say so
    assert parked(wired)
    out, err = capfd.readouterr()
    assert (
        f"motors stopped (the pins in the [wheels] section of the damaged config, {config}): "
        "speed GPIO 5, 6, 13, direction GPIO 22, 23, 24"
    ) in out
    assert "the robot config could not be read" in err
    assert "fix the file and run stop-motors again" in err


def test_the_recorded_pins_come_first_whatever_the_config_says_now(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """The robot ran with 5/6/13; its config was then edited to other pins and broken."""
    run = tmp_path / "run"
    run.mkdir()
    config = tmp_path / "robot.toml"
    config.write_text(WHEELS, encoding="utf-8")
    body = build_pi_body(
        load_config(config),
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7, 4),
        list_devices=FakeDeviceTree().list_devices,
        open_device=FakeDeviceTree().open_device,
        watchdog=False,
        claimed_dir=run,
    )
    body.open()
    assert read_claimed(run) == (WIRED, LightsConfig())
    body.close()
    config.write_text("[wheels]\npwm_pins = [7, 8, 9]\nfrequency = 'x'\n", encoding="utf-8")
    wired = driven_high(factory, WIRED)  # then the process died with the wheels driven
    assert stop(factory, config, runtime=run) == 0
    assert parked(wired)
    out, err = capfd.readouterr()
    assert f"motors stopped (the pins the robot claimed, {run / CLAIMED_FILE})" in out
    assert err == ""


def test_the_service_records_its_pins_in_its_runtime_directory(
    factory: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture[str]
) -> None:
    """systemd sets $RUNTIME_DIRECTORY for ExecStart and ExecStopPost alike; the body writes
    the record before claiming a pin, so even an open that fails half-way leaves it."""
    run = tmp_path / "run"
    run.mkdir()
    monkeypatch.setenv("RUNTIME_DIRECTORY", f"{run}:/elsewhere")
    pytest.importorskip("gpiozero", reason="pip install 'yolo-robot[pi]'")
    from gpiozero import DigitalOutputDevice

    taken = DigitalOutputDevice(16, pin_factory=factory)  # the touch pin: the open fails
    config = RobotConfig(wheels=WIRED)
    body = build_pi_body(
        config,
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7, 4),
        list_devices=FakeDeviceTree().list_devices,
        open_device=FakeDeviceTree().open_device,
        watchdog=False,
    )
    assert body.claimed_dir == run
    with pytest.raises(HardwareError, match="touch sensor on GPIO 16"):
        body.open()
    taken.close()
    wired = driven_high(factory, WIRED)
    assert stop(factory, None) == 0  # no --runtime-dir: the environment's
    assert parked(wired)
    assert "the pins the robot claimed" in capfd.readouterr().out


def test_a_damaged_record_falls_back_to_the_config_and_says_so(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / CLAIMED_FILE).write_text("[wheels]\npwm_pins = [5, 6\n", encoding="utf-8")
    config = tmp_path / "robot.toml"
    config.write_text(WHEELS, encoding="utf-8")
    wired = driven_high(factory, WIRED)
    assert stop(factory, config, runtime=run) == 0  # the valid config names the pins
    assert parked(wired)
    out, err = capfd.readouterr()
    assert f"motors stopped ({config}): speed GPIO 5, 6, 13" in out
    assert "the record of the claimed pins could not be read" in err


@pytest.mark.parametrize(
    "content",
    [
        "[touch]\npinn = 16\n[wheels]\npwm_pins = [5, 6, 5]\n",  # wheels invalid alone
        "[touch]\npinn = 16\n",  # no [wheels] at all: the defaults are its wheels
        '[optical]\ndevice = "mouse\n[wheels]\n[wheels]\n',  # not TOML, no single [wheels]
    ],
)
def test_without_a_valid_wheels_section_the_defaults_are_stopped(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str], content: str
) -> None:
    config = tmp_path / "robot.toml"
    config.write_text(content, encoding="utf-8")
    pins = driven_high(factory, DEFAULT)
    assert stop(factory, config) == 1
    assert parked(pins)
    out, _ = capfd.readouterr()
    assert "motors stopped (" in out and "speed GPIO 19, 17, 20" in out


def test_the_command_line_takes_the_runtime_directory(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit):
        stop_motors_main(["--help"])
    assert "--runtime-dir" in capfd.readouterr().out


@pytest.mark.parametrize("typo", ["", "[touch]\npinn = 16\n"])
def test_a_damaged_wheels_section_stops_its_valid_pins_and_the_defaults(
    factory: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str], typo: str
) -> None:
    config = tmp_path / "robot.toml"
    config.write_text(
        typo + "[wheels]\npwm_pins = [5, 6, 99]\ndirection_pins = [22, 23, 24]\n",
        encoding="utf-8",
    )
    wired = driven_high(factory, WheelsConfig(pwm_pins=(5, 6, 13), direction_pins=(22, 23, 24)))
    del wired[13]  # not named by the file: nothing says it is a motor pin
    defaults = driven_high(factory, DEFAULT)
    assert stop(factory, config) == 1  # stopped, but maybe not every pin the robot drove
    assert parked(wired) and parked(defaults)
    out, err = capfd.readouterr()
    assert "motors stopped (the default pins): speed GPIO 19, 17, 20" in out
    assert "also stopped GPIO 5, 6, 22, 23, 24: the valid pins of the damaged [wheels]" in out
    assert "its [wheels] section is not valid alone either" in err
