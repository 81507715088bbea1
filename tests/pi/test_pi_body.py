"""The Pi body as a whole: open/close, failures, detection, and the import rule."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("gpiozero", reason="pip install 'yolo-robot[pi]'")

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
        RobotConfig(lights=LightsConfig(pin=12, driver="pin", required=True)),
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
        RobotConfig(lights=LightsConfig(pin=12, driver="pin")),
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


#: The device tree's root compatible strings of each model (board, then SoC).
COMPATIBLE = {
    b"Raspberry Pi 4 Model B Rev 1.4\x00": b"raspberrypi,4-model-b\x00brcm,bcm2711\x00",
    b"Raspberry Pi 5 Model B Rev 1.0\x00": b"raspberrypi,5-model-b\x00brcm,bcm2712\x00",
}


def _root(
    tmp_path: Path,
    model: bytes | None,
    gpio: bool = True,
    compatible: bytes | None = None,
    spi: bool = True,
) -> Path:
    if model is not None:
        (tmp_path / "proc/device-tree").mkdir(parents=True)
        (tmp_path / "proc/device-tree/model").write_bytes(model)
        strings = compatible if compatible is not None else COMPATIBLE.get(model)
        if strings is not None:
            (tmp_path / "proc/device-tree/compatible").write_bytes(strings)
    (tmp_path / "dev").mkdir()
    if gpio:
        (tmp_path / "dev/gpiochip0").touch()
    if spi:
        (tmp_path / "dev/spidev0.0").touch()
    return tmp_path


def _all_there(name: str) -> bool:
    return True


def _good_gpiozero(dist: str) -> str:
    return "2.0.1.post3"


def test_detect_a_pi(tmp_path: Path) -> None:
    d = detect(
        _root(tmp_path, b"Raspberry Pi 4 Model B Rev 1.4\x00"),
        has_module=_all_there,
        version=_good_gpiozero,
    )
    assert d.ok and d.is_pi and d.model == "Raspberry Pi 4 Model B Rev 1.4"
    assert "ready" in d.summary()


def test_detect_not_a_pi(tmp_path: Path) -> None:
    d = detect(_root(tmp_path, None))
    assert not d.ok and "not a Raspberry Pi" in d.summary()
    assert not detect(_root(tmp_path / "x", b"Pine64 ROCKPro64\x00")).is_pi


def test_detect_a_pi_without_gpio(tmp_path: Path) -> None:
    d = detect(_root(tmp_path, b"Raspberry Pi 5 Model B Rev 1.0\x00", gpio=False))
    assert d.is_pi and not d.ok and "gpiochip" in d.summary()


PI5 = b"Raspberry Pi 5 Model B Rev 1.0\x00"


def _pi5(tmp_path: Path, *chips: str, pio: bool = True) -> Path:
    root = _root(tmp_path, PI5, gpio=False)
    for chip in chips:
        (root / "dev" / chip).touch()
    if pio:
        (root / "dev/pio0").touch()
    return root


@pytest.mark.parametrize("chips", [("gpiochip0",), ("gpiochip4",), ("gpiochip0", "gpiochip4")])
def test_detect_a_pi5_with_either_chip_numbering(tmp_path: Path, chips: tuple[str, ...]) -> None:
    d = detect(_pi5(tmp_path, *chips), has_module=_all_there, version=_good_gpiozero)
    assert d.ok, d.summary()


def test_detect_says_what_is_wrong_with_the_gpio_chips(tmp_path: Path) -> None:
    d = detect(_pi5(tmp_path / "a"), has_module=_all_there, version=_good_gpiozero)
    assert "neither /dev/gpiochip0 nor /dev/gpiochip4 exists" in d.summary()
    d = detect(
        _pi5(tmp_path / "b", "gpiochip0"),
        has_module=_all_there,
        version=_good_gpiozero,
        usable=lambda p: False,
    )
    assert "/dev/gpiochip0: permission: add the user to the gpio group" in d.summary()


def test_detect_names_the_led_driver_each_model_needs(tmp_path: Path) -> None:
    def without(*gone: str) -> Any:
        return lambda name: name not in gone

    pi4 = detect(
        _root(tmp_path / "a", b"Raspberry Pi 4 Model B Rev 1.4\x00"),
        has_module=without("_rpi_ws281x", "RPi"),
        version=_good_gpiozero,
        usable=lambda p: p.name != "mem",
        lights_driver="pin",
    )
    assert "rpi_ws281x (pip install 'yolo-robot[pi-ws281x]')" in pi4.summary()
    assert "RPi.GPIO" in pi4.summary()
    assert "/dev/mem (rpi_ws281x maps it: root only" in pi4.summary()
    pi5 = detect(
        _pi5(tmp_path / "b", "gpiochip0", pio=False),
        has_module=without("adafruit_raspberry_pi5_neopixel_write"),
        version=_good_gpiozero,
        lights_driver="pin",
    )
    assert "Adafruit-Blinka-Raspberry-Pi5-Neopixel (pip install 'yolo-robot[pi5]')" in pi5.summary()
    assert "/dev/pio0" in pi5.summary()
    assert "rpi_ws281x" not in pi5.summary()  # not the Pi 1-4 driver on a Pi 5


@pytest.mark.parametrize("old", ["2.0", "2.0.1", "2.0.1.post1", "2.0.1.post2"])
def test_detect_wants_the_gpiozero_that_finds_both_pi5_chips(tmp_path: Path, old: str) -> None:
    d = detect(_pi5(tmp_path, "gpiochip0"), has_module=_all_there, version=lambda dist: old)
    assert not d.ok and "gpiozero >= 2.0.1.post3" in d.summary()


@pytest.mark.parametrize(
    ("model", "strings", "chip", "pi5"),
    [
        (b"Raspberry Pi 5 Model B Rev 1.0", b"raspberrypi,5-model-b\0brcm,bcm2712\0", "2712", True),
        (b"Raspberry Pi 500 Rev 1.0", b"raspberrypi,500\0brcm,bcm2712\0", "2712", True),
        (
            b"Raspberry Pi Compute Module 5 Rev 1.0",
            b"raspberrypi,5-compute-module\0brcm,bcm2712\0",
            "2712",
            True,
        ),
        (  # a later stepping of the SoC names itself so on some boards
            b"Raspberry Pi Compute Module 5 Lite Rev 1.0",
            b"raspberrypi,5-compute-module\0brcm,bcm2712d0\0",
            "2712",
            True,
        ),
        (
            b"Raspberry Pi 4 Model B Rev 1.5",
            b"raspberrypi,4-model-b\0brcm,bcm2711\0",
            "2711",
            False,
        ),
        (
            b"Raspberry Pi Compute Module 4 Rev 1.1",
            b"raspberrypi,4-compute-module\0brcm,bcm2711\0",
            "2711",
            False,
        ),
        (
            b"Raspberry Pi Zero 2 W Rev 1.0",
            b"raspberrypi,model-zero-2-w\0brcm,bcm2837\0",
            "2837",
            False,
        ),
        (
            b"Raspberry Pi 3 Model B Plus Rev 1.3",
            b"raspberrypi,3-model-b-plus\0brcm,bcm2837\0",
            "2837",
            False,
        ),
    ],
)
def test_the_pi5_family_is_known_by_its_compatible_strings(
    tmp_path: Path, model: bytes, strings: bytes, chip: str, pi5: bool
) -> None:
    """Not by a model-name substring: the CM5's name has no "Pi 5" in it."""
    d = detect(
        _root(tmp_path, model + b"\0", compatible=strings),
        has_module=_all_there,
        version=_good_gpiozero,
        usable=lambda p: True,  # /dev/mem too: as root
        lights_driver="pin",
    )
    assert (d.is_pi, d.chip, d.pi5) == (True, f"brcm,bcm{chip}", pi5)
    assert d.ok == (not pi5), d.summary()  # no /dev/pio0 here: only the Pi 5 family needs it
    if pi5:
        assert "/dev/pio0" in d.summary() and "rpi_ws281x" not in d.summary()


def test_a_name_alone_does_not_make_a_pi5(tmp_path: Path) -> None:
    """A tree with a Pi 5-like model and a Pi 4 SoC is a Pi 4 (the SoC decides)."""
    d = detect(
        _root(tmp_path, b"Raspberry Pi 5 Model B Rev 1.0\0", compatible=b"brcm,bcm2711\0"),
        has_module=_all_there,
        version=_good_gpiozero,
    )
    assert d.is_pi and not d.pi5 and d.chip == "brcm,bcm2711"


def test_the_spi_driver_needs_the_spi_device(tmp_path: Path) -> None:
    pi4 = b"Raspberry Pi 4 Model B Rev 1.4\x00"
    off = detect(
        _root(tmp_path / "a", pi4, spi=False), has_module=_all_there, version=_good_gpiozero
    )
    assert "/dev/spidev0.0 (SPI is off: dtparam=spi=on" in off.summary()
    denied = detect(
        _root(tmp_path / "b", pi4),
        has_module=_all_there,
        version=_good_gpiozero,
        usable=lambda p: p.name != "spidev0.0",
    )
    assert "/dev/spidev0.0 (permission: add the user to the spi group)" in denied.summary()
    assert detect(_root(tmp_path / "c", pi4), has_module=_all_there, version=_good_gpiozero).ok
