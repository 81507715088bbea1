"""Fixtures for the Pi drivers off a Pi: gpiozero mock pins, fake input devices and pixels."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from yolo_robot.body.config import RobotConfig
from yolo_robot.body.pi import PiBody, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakeInputDevice, FakePixels


def _on_pi() -> bool:
    try:
        return b"Raspberry Pi" in Path("/proc/device-tree/model").read_bytes()
    except OSError:
        return False


ON_PI = _on_pi()

if not ON_PI:
    # Blinka's mock board, so `import board` works here; set before anything imports it.
    os.environ.setdefault("BLINKA_OS_AGNOSTIC", "1")


class Clock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += max(seconds, 0.0)


@pytest.fixture
def clock() -> Clock:
    return Clock()


@pytest.fixture
def factory() -> Iterator[object]:
    mock = pytest.importorskip("gpiozero.pins.mock", reason="pip install 'yolo-robot[pi]'")
    f = mock.MockFactory(pin_class=mock.MockPWMPin)
    yield f
    f.reset()


@pytest.fixture
def tree() -> FakeDeviceTree:
    t = FakeDeviceTree()
    t.plug(FakeInputDevice("/dev/input/event0", "Power Button", caps={1: [116]}))
    t.plug(FakeInputDevice("/dev/input/event3", "PixArt USB Optical Mouse"))
    return t


@pytest.fixture
def pixels() -> list[FakePixels]:
    return []


@pytest.fixture
def body(
    factory: object, tree: FakeDeviceTree, pixels: list[FakePixels], clock: Clock
) -> Iterator[PiBody]:
    def make_pixels(cfg: object) -> FakePixels:
        p = FakePixels(7, 4)
        pixels.append(p)
        return p

    b = build_pi_body(
        RobotConfig(),
        pin_factory=factory,
        pixels_factory=make_pixels,
        list_devices=tree.list_devices,
        open_device=tree.open_device,
        clock=clock,
    )
    b.open()
    yield b
    b.close()
