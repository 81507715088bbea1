"""Is this a Raspberry Pi that can drive the robot? Cheap: a few file reads, no imports."""

from __future__ import annotations

import importlib.util
import platform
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


def detect(root: Path = Path("/"), *, check_modules: bool = True) -> Detection:
    """Look at the device tree, the GPIO character devices and the installed packages."""
    model = _model(root)
    if model is None or "Raspberry Pi" not in model:
        return Detection(False, model or f"{platform.system()} {platform.machine()}")
    missing: list[str] = []
    if not any((root / "dev").glob("gpiochip*")):
        missing.append("GPIO (/dev/gpiochip*)")
    if check_modules:
        absent = sorted({pkg for mod, pkg in _MODULES.items() if not _has_module(mod)})
        if absent:
            missing.append(f"packages {', '.join(absent)} (pip install 'yolo-robot[pi]')")
    return Detection(True, model, tuple(missing))


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False
