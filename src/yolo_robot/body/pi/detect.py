"""Is this a Raspberry Pi that can drive the robot? Cheap: a few file reads, no imports."""

from __future__ import annotations

import importlib.util
import os
import platform
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

__all__ = ["CHIPS", "Detection", "compatible", "detect", "is_pi5_family"]

#: Python modules the Pi body needs (import name → what provides it).
_MODULES = {
    "gpiozero": "gpiozero",
    "evdev": "evdev",
}


@dataclass(frozen=True, slots=True)
class Detection:
    """What was found; ``ok`` when the robot's drivers can start here.

    Motors, touch pad and LEDs cannot be seen from software, so "ok" means a Pi with GPIO
    and the driver packages; ``selftest`` checks the rest with a person watching.
    """

    is_pi: bool
    model: str
    missing: tuple[str, ...] = ()
    #: The SoC from the device tree's compatible strings ("brcm,bcm2712"), "" if unknown.
    chip: str = ""
    #: The Pi 5 family (Pi 5, Pi 500, Compute Module 5): the RP1's GPIO and LED drivers.
    pi5: bool = False

    @property
    def ok(self) -> bool:
        return self.is_pi and not self.missing

    def summary(self) -> str:
        if not self.is_pi:
            return f"no robot hardware found (this is not a Raspberry Pi: {self.model})"
        if self.missing:
            return f"{self.model}: cannot drive the robot, missing {'; '.join(self.missing)}"
        return f"{self.model}: robot drivers ready"


_TREES = ("proc/device-tree", "sys/firmware/devicetree/base")


def _read_tree(root: Path, name: str) -> bytes | None:
    for tree in _TREES:
        try:
            return (root / tree / name).read_bytes()
        except OSError:
            continue
    return None


def _model(root: Path) -> str | None:
    data = _read_tree(root, "model")
    return None if data is None else data.rstrip(b"\x00\n").decode("utf-8", "replace")


#: The Raspberry Pi SoCs by device-tree compatible string: the models on each, and the
#: LED driver Blinka's NeoPixel uses on a data pin (lights.driver = "pin"); the default
#: "spi" driver is the same on all. docs/robot.md's table is tested against this.
CHIPS: dict[str, tuple[str, str]] = {
    "brcm,bcm2835": ("Pi 1, Zero, Zero W", "rpi_ws281x (PWM + DMA, root)"),
    "brcm,bcm2836": ("Pi 2", "rpi_ws281x (PWM + DMA, root)"),
    "brcm,bcm2837": ("Pi 3, 3+, Zero 2 W, CM3", "rpi_ws281x (PWM + DMA, root)"),
    "brcm,bcm2711": ("Pi 4, Pi 400, CM4", "rpi_ws281x (PWM + DMA, root)"),
    "brcm,bcm2712": ("Pi 5, Pi 500, CM5", "the RP1's PIO (/dev/pio0)"),
}
_PI5_CHIP = "brcm,bcm2712"


def compatible(root: Path = Path("/")) -> tuple[str, ...]:
    """The device tree's root compatible strings, most specific first (board, then SoC)."""
    data = _read_tree(root, "compatible")
    if data is None:
        return ()
    return tuple(s.decode("ascii", "replace") for s in data.split(b"\x00") if s)


def _chip(strings: tuple[str, ...]) -> str:
    """The SoC: its string, or a stepping of it ("brcm,bcm2712d0" on some CM5s)."""
    for s in strings:
        for chip in CHIPS:
            if s == chip or (s.startswith(chip) and s[len(chip) :].isalnum()):
                return chip
    return ""


def is_pi5_family(strings: tuple[str, ...]) -> bool:
    """The Pi 5 family by what the device tree says it is compatible with: the BCM2712 SoC
    (the Pi 5, the Pi 500 and the Compute Module 5 all list it), not a model-name test."""
    return _chip(strings) == _PI5_CHIP


#: The LED driver's modules (import name -> what to install) by lights.driver and model.
_LED_MODULES_SPI = {
    "neopixel_spi": "adafruit-circuitpython-neopixel-spi (pip install 'yolo-robot[pi]')",
    "Adafruit_PureIO": "Adafruit-PureIO (pip install 'yolo-robot[pi]')",
}
_LED_MODULES_PIN = {
    "board": "Adafruit-Blinka (pip install 'yolo-robot[pi]')",
    "neopixel": "adafruit-circuitpython-neopixel (pip install 'yolo-robot[pi]')",
}
_LED_MODULES_PI5 = {
    "adafruit_raspberry_pi5_neopixel_write": "Adafruit-Blinka-Raspberry-Pi5-Neopixel "
    "(pip install 'yolo-robot[pi5]')",
}
_LED_MODULES_PI1_4 = {
    "RPi": "RPi.GPIO (pip install RPi.GPIO, or apt install python3-rpi.gpio)",
    "_rpi_ws281x": "rpi_ws281x (pip install 'yolo-robot[pi-ws281x]')",
}
#: The SPI device the spi driver writes (SPI0, chip select 0).
SPI_DEVICE = "spidev0.0"
#: The first gpiozero that finds the Pi 5's GPIO both as gpiochip4 (kernels before 6.6.45)
#: and as gpiochip0 (since): 2.0.1 hard-codes gpiochip4; 2.0.1.post1 and .post2 test for it
#: but lack ``import os`` in pins/lgpio.py (NameError on a Pi 5); .post3 has both.
GPIOZERO_MIN = "2.0.1.post3"


def _version_key(text: str) -> tuple[int, int, int, int] | None:
    m = re.match(r"(\d+)\.(\d+)(?:\.(\d+))?(?:\.post(\d+))?", text)
    if m is None:
        return None
    major, minor, micro, post = m.groups()
    return (int(major), int(minor), int(micro or 0), int(post or 0))


def _installed_version(dist: str) -> str | None:
    from importlib import metadata

    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def _usable(path: Path) -> bool:
    return os.access(path, os.R_OK | os.W_OK)


def _gpio_problem(root: Path, pi5: bool, usable: Callable[[Path], bool]) -> str | None:
    """What is wrong with the GPIO character devices, or None."""
    names = ("gpiochip0", "gpiochip4") if pi5 else ("gpiochip0",)
    present = [root / "dev" / n for n in names if (root / "dev" / n).exists()]
    if not present:
        if not pi5 and any((root / "dev").glob("gpiochip*")):
            return None  # an older kernel's numbering: gpiozero finds it
        wanted = " nor ".join(f"/dev/{n}" for n in names)
        return f"GPIO ({'neither ' if pi5 else ''}{wanted} exists: is the kernel too old?)"
    if not any(usable(p) for p in present):
        shown = ", ".join(f"/dev/{p.name}" for p in present)
        return f"GPIO ({shown}: permission: add the user to the gpio group, or run as root)"
    return None


def detect(
    root: Path = Path("/"),
    *,
    check_modules: bool = True,
    has_module: Callable[[str], bool] | None = None,
    version: Callable[[str], str | None] | None = None,
    usable: Callable[[Path], bool] = _usable,
    lights_driver: str = "spi",
) -> Detection:
    """Look at the device tree, the GPIO and LED devices and the installed packages
    (those of ``lights_driver``, the config's ``lights.driver``)."""
    model = _model(root)
    strings = compatible(root)
    board = any(s.startswith("raspberrypi,") for s in strings)
    if not board and (model is None or "Raspberry Pi" not in model):
        return Detection(False, model or f"{platform.system()} {platform.machine()}")
    model = model or strings[0]
    chip = _chip(strings)
    pi5 = chip == _PI5_CHIP
    missing: list[str] = []
    problem = _gpio_problem(root, pi5, usable)
    if problem:
        missing.append(problem)
    if check_modules:
        found = has_module or _has_module
        absent = sorted({pkg for mod, pkg in _MODULES.items() if not found(mod)})
        if absent:
            missing.append(f"packages {', '.join(absent)} (pip install 'yolo-robot[pi]')")
        if lights_driver == "spi":
            leds = _LED_MODULES_SPI
        else:
            leds = {**_LED_MODULES_PIN, **(_LED_MODULES_PI5 if pi5 else _LED_MODULES_PI1_4)}
        for mod, pkg in leds.items():
            if not found(mod):
                missing.append(f"the LED driver's {pkg}")
        if "gpiozero" not in absent:
            have = (version or _installed_version)("gpiozero")
            key = _version_key(have or "")
            if key is None or key < _version_key(GPIOZERO_MIN):  # type: ignore[operator]
                missing.append(
                    f"gpiozero >= {GPIOZERO_MIN} (found {have}; pip install -U gpiozero)"
                )
    problem = _led_device_problem(root, pi5, lights_driver, usable)
    if problem:
        missing.append(problem)
    return Detection(True, model, tuple(missing), chip=chip, pi5=pi5)


def _led_device_problem(
    root: Path, pi5: bool, driver: str, usable: Callable[[Path], bool]
) -> str | None:
    """What keeps the LED driver from its device, or None."""
    if driver == "spi":
        spi = root / "dev" / SPI_DEVICE
        if not spi.exists():
            return (
                f"the LED driver's /dev/{SPI_DEVICE} (SPI is off: dtparam=spi=on in "
                "/boot/firmware/config.txt, then reboot)"
            )
        if not usable(spi):
            return f"the LED driver's /dev/{SPI_DEVICE} (permission: add the user to the spi group)"
        return None
    if pi5:
        if not (root / "dev" / "pio0").exists():
            return "the LED driver's /dev/pio0 (update the firmware and kernel; see docs/robot.md)"
        return None
    if not usable(root / "dev" / "mem"):
        return (
            "the LED driver's /dev/mem (rpi_ws281x maps it: root only; or wire the jewel to "
            'GPIO 10 and use lights.driver = "spi", see docs/robot.md)'
        )
    return None


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False
