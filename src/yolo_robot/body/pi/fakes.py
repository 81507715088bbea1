"""Stand-ins for the hardware libraries, so the Pi drivers run anywhere.

``FakeInputDevice`` behaves like an ``evdev.InputDevice`` (capabilities, a non-blocking
``read`` of queued events, ENODEV once unplugged) and ``FakeDeviceTree`` like
``/dev/input`` (list and open by path, unplug and replug). ``FakePixels`` records what a
``neopixel.NeoPixel`` would have shown. Real evdev ``InputEvent`` objects may be queued;
`Event` has the same fields for machines without evdev.
"""

from __future__ import annotations

import errno
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from yolo_robot.body.config import WheelsConfig
from yolo_robot.body.pi.optical import BTN_MOUSE, EV_KEY, EV_REL, EV_SYN, REL_X, REL_Y

__all__ = [
    "MOUSE_CAPS",
    "Event",
    "FakeDeviceTree",
    "FakeInputDevice",
    "FakePixels",
    "mock_wheel_pins",
    "motion",
    "motor_duties_zero",
    "motor_pins_zero",
]

#: What a USB optical mouse reports (a subset).
MOUSE_CAPS: dict[int, list[int]] = {
    EV_SYN: [0],
    EV_KEY: [BTN_MOUSE, BTN_MOUSE + 1, BTN_MOUSE + 2],
    EV_REL: [REL_X, REL_Y, 8],
}


class Event(NamedTuple):
    """The fields of ``evdev.InputEvent``."""

    sec: int
    usec: int
    type: int
    code: int
    value: int


def motion(dx: int, dy: int, t: float = 0.0) -> list[Any]:
    """The events a mouse sends for one motion report: REL_X, REL_Y, SYN_REPORT.

    Real ``evdev.InputEvent`` objects where python-evdev is installed (the driver then sees
    exactly what the kernel gives it); look-alike tuples elsewhere.
    """
    make: Callable[..., Any] = Event
    try:
        from evdev import InputEvent

        make = InputEvent
    except ImportError:
        pass
    sec, usec = int(t), int((t % 1) * 1e6)
    out = []
    if dx:
        out.append(make(sec, usec, EV_REL, REL_X, dx))
    if dy:
        out.append(make(sec, usec, EV_REL, REL_Y, dy))
    out.append(make(sec, usec, EV_SYN, 0, 0))
    return out


@dataclass
class FakeInputDevice:
    path: str
    name: str
    caps: Mapping[int, Sequence[Any]] = field(default_factory=lambda: dict(MOUSE_CAPS))
    queue: list[Any] = field(default_factory=list)
    unplugged: bool = False
    closed: bool = False
    grabbed: bool = False
    reads: int = 0
    #: Events one ``read`` returns at most (python-evdev's ``device_read_many``: 64).
    per_read: int = 64

    def capabilities(self) -> Mapping[int, Sequence[Any]]:
        return self.caps

    def push(self, *events: Any) -> None:
        self.queue.extend(events)

    def read(self) -> Iterator[Any]:
        self.reads += 1
        if self.unplugged:
            raise OSError(errno.ENODEV, "No such device")
        if not self.queue:
            raise BlockingIOError(errno.EAGAIN, "Resource temporarily unavailable")
        events, self.queue = self.queue[: self.per_read], self.queue[self.per_read :]
        yield from events

    def grab(self) -> None:
        self.grabbed = True

    def close(self) -> None:
        self.closed = True


@dataclass
class FakeDeviceTree:
    """``/dev/input``: the devices plugged in now."""

    devices: dict[str, FakeInputDevice] = field(default_factory=dict)
    opened: list[str] = field(default_factory=list)

    def plug(self, device: FakeInputDevice) -> FakeInputDevice:
        device.unplugged = False
        device.closed = False
        self.devices[device.path] = device
        return device

    def unplug(self, path: str) -> None:
        self.devices.pop(path).unplugged = True

    def list_devices(self) -> list[str]:
        return sorted(self.devices)

    def open_device(self, path: str) -> FakeInputDevice:
        if path not in self.devices:
            raise FileNotFoundError(errno.ENOENT, "No such file or directory", path)
        self.opened.append(path)
        dev = self.devices[path]
        dev.closed = False
        return dev


@dataclass
class FakePixels:
    """Records fills and shows like ``neopixel.NeoPixel(auto_write=False)``."""

    n: int
    bpp: int = 4
    pixels: list[tuple[int, ...]] = field(default_factory=list)
    shown: list[tuple[int, ...]] = field(default_factory=list)
    deinited: bool = False

    def __post_init__(self) -> None:
        self.pixels = [(0,) * self.bpp] * self.n

    def fill(self, color: Any) -> None:
        value = tuple(color)
        if len(value) != self.bpp:
            raise ValueError(f"expected {self.bpp} channels, got {value!r}")
        self.pixels = [value] * self.n

    def show(self) -> None:
        self.shown.append(self.pixels[0])

    def deinit(self) -> None:
        self.deinited = True


def mock_wheel_pins(factory: Any, config: WheelsConfig | None = None) -> list[tuple[float, bool]]:
    """(duty, direction pin high) of each wheel as gpiozero's ``MockFactory`` pins show it."""
    c = config or WheelsConfig()
    return [
        (float(factory.pin(p).state), bool(factory.pin(d).state))
        for p, d in zip(c.pwm_pins, c.direction_pins, strict=True)
    ]


def motor_duties_zero(factory: Any, config: WheelsConfig | None = None) -> bool:
    """Are the three speed (PWM) pins at 0, the wheels off whatever their direction pins?"""
    c = config or WheelsConfig()
    return all(factory.pin(p).state == 0 for p in c.pwm_pins)


def motor_pins_zero(factory: Any, config: WheelsConfig | None = None) -> bool:
    """Are all six motor pins (speed and direction) at 0 on the mock factory?"""
    c = config or WheelsConfig()
    return all(factory.pin(p).state == 0 for p in (*c.pwm_pins, *c.direction_pins))
