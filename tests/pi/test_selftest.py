"""The guided self-test on mock pins and fake devices, in no real time."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

import pytest

from yolo_robot.apps.robot_cli import cmd_selftest
from yolo_robot.apps.selftest import SelftestOptions, format_table, run_selftest
from yolo_robot.body.config import LightsConfig, RobotConfig
from yolo_robot.body.pi import PiBody, build_pi_body
from yolo_robot.body.pi.fakes import (
    FakeDeviceTree,
    FakePixels,
    mock_wheel_pins,
    motion,
    motor_pins_zero,
)


class Console:
    def __init__(self, answers: list[str]) -> None:
        self.answers = answers
        self.said: list[str] = []
        self.lives: list[str] = []
        self.asked: list[str] = []

    def say(self, text: str) -> None:
        self.said.append(text)

    def live(self, text: str) -> None:
        self.lives.append(text)

    def ask(self, prompt: str) -> str:
        self.asked.append(prompt)
        return self.answers.pop(0) if self.answers else ""


class World:
    """A fake clock whose sleep also plays the person: touches, pushes, and records pins."""

    def __init__(self, factory: Any, tree: FakeDeviceTree) -> None:
        self.now = 0.0
        self.factory = factory
        self.tree = tree
        self.pins: list[list[tuple[float, bool]]] = []
        self.script: list[Callable[[World], None]] = []

    def __call__(self) -> float:
        return self.now

    def sleep(self, s: float) -> None:
        self.pins.append(mock_wheel_pins(self.factory))
        self.now += s
        for step in self.script:
            step(self)


def make(
    factory: Any, tree: FakeDeviceTree, clock: Callable[[], float]
) -> tuple[PiBody, list[FakePixels]]:
    pixels: list[FakePixels] = []

    def strip(cfg: object) -> FakePixels:
        pixels.append(FakePixels(7, 4))
        return pixels[-1]

    body = build_pi_body(
        pin_factory=factory,
        pixels_factory=strip,
        list_devices=tree.list_devices,
        open_device=tree.open_device,
        clock=clock,
    )
    return body, pixels


def person(touch_from: float, touch_to: float, push_from: float) -> Callable[[World], None]:
    def act(w: World) -> None:
        pin = w.factory.pin(16)
        if touch_from <= w.now < touch_to:
            pin.drive_low()
        else:
            pin.drive_high()
        mouse = w.tree.devices.get("/dev/input/event3")
        if w.now >= push_from and mouse is not None:
            mouse.push(*motion(7, -5))

    return act


def test_everything_passes(factory: Any, tree: FakeDeviceTree) -> None:
    world = World(factory, tree)
    body, pixels = make(factory, tree, world)
    # Lights take 3.2 s and the wheels 4.8 s of (fake) time; then the person touches, pushes.
    world.script.append(person(9.0, 10.0, 11.0))
    console = Console(["y", "", "y", "y", "y"])
    results = run_selftest(body, console, clock=world, sleep=world.sleep)
    table = format_table(results)
    assert all(r.passed for r in results), table
    assert [r.name for r in results] == [
        "lights",
        "wheel 1",
        "wheel 2",
        "wheel 3",
        "touch",
        "optical sensor",
        "push",
    ]
    # Lights: red, green, blue, white (on the white LED), then off.
    assert pixels[0].shown[:6] == [
        (0, 0, 0, 0),
        (255, 0, 0, 0),
        (0, 255, 0, 0),
        (0, 0, 255, 0),
        (0, 0, 0, 255),
        (0, 0, 0, 0),
    ]
    # Each wheel alone, forwards then backwards, at half duty.
    # The wheel watchdog (0.2 s) ran all along and never had to stop a wheel: the check
    # drove each spinning wheel every tick; each wheel spun its full 0.6 s each way.
    assert body.watchdog is not None and body.watchdog.trips == 0
    spinning = sum(1 for p in world.pins if any(d > 0 for d, _ in p))
    assert 6 * 30 <= spinning <= 6 * 31  # 0.6 s in 0.02 s sleeps (float sums: maybe one more)
    driven = [p for p in world.pins if any(d > 0 for d, _ in p)]
    driven = [p for k, p in enumerate(driven) if k == 0 or p != driven[k - 1]]
    assert driven == [
        [(0.5, True), (0.0, False), (0.0, False)],
        [(0.5, False), (0.0, False), (0.0, False)],
        [(0.0, False), (0.5, True), (0.0, False)],
        [(0.0, False), (0.5, False), (0.0, False)],
        [(0.0, False), (0.0, False), (0.5, True)],
        [(0.0, False), (0.0, False), (0.5, False)],
    ]
    assert any("HELD" in line for line in console.lives)
    assert any(line.startswith("optical: x=") for line in console.lives)
    assert motor_pins_zero(factory) and pixels[0].deinited
    assert "self-test: 7 of 7 checks passed; all checks passed" in table


def test_failures_are_reported(factory: Any) -> None:
    world = World(factory, FakeDeviceTree())
    body, _ = make(factory, FakeDeviceTree(), world)  # no optical sensor plugged in
    console = Console(["n", "", "y", "n", "y"])
    results = run_selftest(
        body, console, SelftestOptions(touch_timeout=2.0), clock=world, sleep=world.sleep
    )
    verdict = {r.name: (r.passed, r.detail) for r in results}
    assert verdict["lights"] == (False, "not seen")
    assert verdict["wheel 2"] == (False, "not seen")
    assert verdict["touch"] == (False, "no touch in 2 s")
    assert verdict["optical sensor"][0] is False and verdict["push"][0] is False
    assert world.now < 30  # the timeouts ran on the fake clock


def test_yes_asks_nothing_and_hardware_failure_is_one_row(
    factory: Any, tree: FakeDeviceTree
) -> None:
    world = World(factory, tree)
    body, _ = make(factory, tree, world)
    world.script.append(person(9.0, 10.0, 11.0))
    console = Console([])
    results = run_selftest(
        body, console, SelftestOptions(assume_yes=True), clock=world, sleep=world.sleep
    )
    assert console.asked == [] and all(r.passed for r in results)
    assert results[0].detail == "driven; not confirmed (--yes)"

    def broken(cfg: object) -> FakePixels:
        raise RuntimeError("ws2811_init failed with code -5 (mmap() failed)")

    # Optional lights that do not start: a failed row with the reason; the rest still runs.
    dark = build_pi_body(RobotConfig(), pin_factory=factory, pixels_factory=broken)
    rows = run_selftest(
        dark, Console([]), SelftestOptions(assume_yes=True), clock=world, sleep=world.sleep
    )
    assert [r.name for r in rows][:4] == ["lights", "wheel 1", "wheel 2", "wheel 3"]
    assert not rows[0].passed and rows[0].detail.startswith("did not start: lights on GPIO 10")
    assert all(r.passed for r in rows[1:4])
    # lights.required = true: nothing runs without them.
    bad = build_pi_body(
        RobotConfig(lights=LightsConfig(required=True)), pin_factory=factory, pixels_factory=broken
    )
    rows = run_selftest(bad, Console([]), clock=world, sleep=world.sleep)
    assert len(rows) == 1 and rows[0].name == "hardware" and not rows[0].passed


@pytest.mark.parametrize(("answers", "code"), [(["y", "", "y", "y", "y"], 0), (["n"], 1)])
def test_command_exit_code(
    factory: Any,
    tree: FakeDeviceTree,
    capsys: pytest.CaptureFixture[str],
    answers: list[str],
    code: int,
) -> None:
    world = World(factory, tree)
    body, _ = make(factory, tree, world)
    world.script.append(person(9.0, 10.0, 11.0))
    args = argparse.Namespace(stop=False, yes=False, timeout=15.0, config=None)
    assert (
        cmd_selftest(args, body=body, console=Console(answers), clock=world, sleep=world.sleep)
        == code
    )
    assert "check" in capsys.readouterr().out
