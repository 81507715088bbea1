"""Is this a Raspberry Pi that can drive the robot? Cheap: a few file reads, no imports."""

from __future__ import annotations

import importlib.util
import os
import platform
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Detection", "detect"]

#: Python modules the Pi body needs (import name → what provides it).
_MODULES = {
    "gpiozero": "gpiozero",
    "evdev": "evdev",
    "board": "Adafruit-Blinka",
    "neopixel": "adafruit-circuitpython-neopixel",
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

    @property
    def ok(self) -> bool:
        return self.is_pi and not self.missing

    def summary(self) -> str:
        if not self.is_pi:
            return f"no robot hardware found (this is not a Raspberry Pi: {self.model})"
        if self.missing:
            return f"{self.model}: cannot drive the robot, missing {'; '.join(self.missing)}"
        return f"{self.model}: robot drivers ready"


def _model(root: Path) -> str | None:
    for rel in ("proc/device-tree/model", "sys/firmware/devicetree/base/model"):
        try:
            return (root / rel).read_bytes().rstrip(b"\x00\n").decode("utf-8", "replace")
        except OSError:
            continue
    return None


#: The LED driver's modules on each model (import name → what to install).
_LED_MODULES_PI5 = {
    "adafruit_raspberry_pi5_neopixel_write": "Adafruit-Blinka-Raspberry-Pi5-Neopixel "
    "(pip install 'yolo-robot[pi5]')",
}
_LED_MODULES_PI1_4 = {
    "RPi": "RPi.GPIO (pip install RPi.GPIO, or apt install python3-rpi.gpio)",
    "_rpi_ws281x": "rpi_ws281x (pip install rpi_ws281x)",
}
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
) -> Detection:
    """Look at the device tree, the GPIO character devices and the installed packages."""
    model = _model(root)
    if model is None or "Raspberry Pi" not in model:
        return Detection(False, model or f"{platform.system()} {platform.machine()}")
    pi5 = "Raspberry Pi 5" in model
    missing: list[str] = []
    problem = _gpio_problem(root, pi5, usable)
    if problem:
        missing.append(problem)
    if check_modules:
        found = has_module or _has_module
        absent = sorted({pkg for mod, pkg in _MODULES.items() if not found(mod)})
        if absent:
            missing.append(f"packages {', '.join(absent)} (pip install 'yolo-robot[pi]')")
        leds = _LED_MODULES_PI5 if pi5 else _LED_MODULES_PI1_4
        for mod, pkg in leds.items():
            if not found(mod):
                missing.append(f"the LED driver's {pkg}")
        if pi5 and not (root / "dev" / "pio0").exists():
            missing.append(
                "the LED driver's /dev/pio0 (update the firmware and kernel; see docs/robot.md)"
            )
        if "gpiozero" not in absent:
            have = (version or _installed_version)("gpiozero")
            key = _version_key(have or "")
            if key is None or key < _version_key(GPIOZERO_MIN):  # type: ignore[operator]
                missing.append(
                    f"gpiozero >= {GPIOZERO_MIN} (found {have}; pip install -U gpiozero)"
                )
    return Detection(True, model, tuple(missing))


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False
