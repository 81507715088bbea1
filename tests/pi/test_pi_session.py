"""The session runner on the Pi body with mock pins: behaviours reach the pins, touch stops
the wheels at the next tick, and every way out leaves the motor pins at 0."""

from __future__ import annotations

import math
import os
import signal
from collections.abc import Callable
from typing import Any

import pytest

from tests.pi.wheel_checks import ReversalWatcher
from yolo_robot.behaviors.motion import MOVEMENTS, Move
from yolo_robot.body.pi import PiBody, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels, mock_wheel_pins, motor_pins_zero
from yolo_robot.characters.loader import load_character_text
from yolo_robot.clock import VirtualClock
from yolo_robot.kinematics import wheel_command
from yolo_robot.log import SessionLog
from yolo_robot.planner import Decision
from yolo_robot.session import Session

RATE = 50.0

MOVER = """
name = "Mover"
[general]
minimum_touch_seconds = 1.0
[general.hello]
move = {{ shape = "{shape}", speed = 70, direction = "{direction}", \
repetitions = 2, seconds = 1.5 }}
[general.puppeteer]
blink = {{ kind = "instant", color = "white", brightness = "high", repetitions = 0, seconds = 1.0 }}
"""

# Spec §3 paths, written out independently of the behaviours module.
_TAU = 2 * math.pi
SPEC_PATHS: dict[str, list[tuple[float, float]]] = {
    "straight": [(1, 0)],
    "spikes": [(1, 1), (1, -1)],
    "rect": [(1, 0), (0, 1), (1, 0), (0, -1)],
    "forward_and_back": [(1, 0), (-1, 0)],
    "circle": [(math.cos(_TAU * i / 24), math.sin(_TAU * i / 24)) for i in range(24)],
    "loops": [(20 * math.cos(_TAU * i / 24) - 16, 20 * math.sin(_TAU * i / 24)) for i in range(24)],
    "curved": [(3.33, 20 * math.sin(_TAU * i / 24)) for i in range(48)],
}


def spec_index(n: int, direction: str, elapsed: float, d: float) -> tuple[bool, int] | None:
    """(reversed?, vector index) at ``elapsed``; None right at a step boundary."""
    rep = math.floor(elapsed / d + 1e-9)
    frac = elapsed / d - rep
    pos = frac * n
    if abs(pos - round(pos)) < 1e-6 and round(pos) not in (0, n):
        return None
    reverse = direction == "reverse" or (direction == "alternating" and rep % 2 == 1)
    return reverse, min(math.floor(pos + 1e-9), n - 1)


def spec_vector(shape: str, direction: str, elapsed: float, d: float) -> Any:
    path = SPEC_PATHS[shape]
    found = spec_index(len(path), direction, elapsed, d)
    if found is None:
        return None
    reverse, i = found
    steps = [(-x, -y) for x, y in reversed(path)] if reverse else path
    return steps[i]


def make_body(
    factory: Any,
    tree: FakeDeviceTree,
    pixels: list[FakePixels],
    clock: VirtualClock | None = None,
) -> PiBody:
    """The Pi body; its drivers keep time by ``clock`` (the session's own, in virtual time)."""

    def strip(cfg: object) -> FakePixels:
        pixels.append(FakePixels(7, 4))
        return pixels[-1]

    return build_pi_body(
        pin_factory=factory,
        pixels_factory=strip,
        list_devices=tree.list_devices,
        open_device=tree.open_device,
        **({"clock": clock.now} if clock is not None else {}),
    )


def run(
    text: str,
    body: PiBody,
    factory: Any,
    touch: Callable[[float], bool],
    *,
    seconds: float = 5.0,
    extra: Callable[[Session], None] | None = None,
    signals: bool = False,
    clock: VirtualClock | None = None,
) -> tuple[Session, list[tuple[float, Any, list[tuple[float, bool]]]]]:
    """Run a session; before each tick the touch pin is set from ``touch(t)``."""
    ticks: list[tuple[float, Any, list[tuple[float, bool]]]] = []
    pin = factory.pin(16)

    def listener(s: Session, d: Decision) -> None:
        ticks.append((s.now, s.wheels, mock_wheel_pins(factory)))
        nxt = s.now + 1 / RATE
        pin.drive_low() if touch(nxt) else pin.drive_high()
        if extra is not None:
            extra(s)

    session = Session(
        log=SessionLog(None),
        character=load_character_text(text),
        body=body,
        clock=clock or VirtualClock(),
        seed=1,
        rate=RATE,
        max_seconds=seconds,
        handle_signals=signals,
        tick_listeners=[listener],
    )
    session.run()
    return session, ticks


def events(session: Session, kind: str) -> list[dict[str, Any]]:
    return [r for r in session.log.records if r["type"] == kind]


def same(pins: list[tuple[float, bool]], cmd: Any) -> bool:
    return all(
        abs(pins[i][0] - cmd.duties[i]) < 1e-9 and pins[i][1] == cmd.forward[i] for i in range(3)
    )


def brief_touch(t: float) -> bool:
    return 0.1 <= t < 0.3  # shorter than the minimum touch: only the hello follows


# The spec's fixed paths; movements that depend on the context (echo replays the child's
# path) are tested where that context exists (tests/api/test_echo.py).
@pytest.mark.parametrize("shape", sorted(SPEC_PATHS))
@pytest.mark.parametrize("direction", ["forward", "reverse", "alternating"])
def test_every_movement_reaches_the_pins_over_time(
    factory: Any, tree: FakeDeviceTree, shape: str, direction: str
) -> None:
    assert set(MOVEMENTS) >= set(SPEC_PATHS)
    clock = VirtualClock()
    body = make_body(factory, tree, [], clock)
    text = MOVER.format(shape=shape, direction=direction)
    watch = ReversalWatcher(factory)
    session, ticks = run(
        text, body, factory, brief_touch, clock=clock, extra=lambda s: watch.tick(s.now, s.wheels)
    )
    hello = [e for e in events(session, "behavior_start") if e["role"] == "hello"]
    assert len(hello) == 1
    t0 = hello[0]["t"]
    checked = 0
    for t, cmd, _ in ticks:  # the pins show what the loop commanded (watch.tick checks)
        elapsed = t - t0
        if 0 <= elapsed < 3.0 - 1e-9:
            v = spec_vector(shape, direction, elapsed, 1.5)
            if v is not None:
                assert cmd == wheel_command(v[0], v[1], 70), (shape, direction, elapsed)
                checked += 1
        elif elapsed >= 3.0 + 1e-9:
            assert cmd.is_stopped
    assert checked > 100
    assert motor_pins_zero(factory)


def test_touch_stops_the_wheels_at_the_next_tick_and_starts_the_puppeteer(
    factory: Any, tree: FakeDeviceTree
) -> None:
    pixels: list[FakePixels] = []
    body = make_body(factory, tree, pixels)
    text = MOVER.format(shape="straight", direction="forward").replace(
        "repetitions = 2, seconds = 1.5", "repetitions = 3, seconds = 2.0"
    )

    def touch(t: float) -> bool:
        return 0.1 <= t < 0.3 or t >= 2.0

    light_at: dict[float, tuple[int, ...]] = {}

    def lights(s: Session) -> None:
        light_at[round(s.now, 6)] = pixels[0].pixels[0]

    session, ticks = run(text, body, factory, touch, seconds=3.0, extra=lights)
    first_held = next(i for i, (t, _, _) in enumerate(ticks) if t >= 2.0 - 1e-9)
    _, cmd_before, pins_before = ticks[first_held - 1]
    assert not cmd_before.is_stopped and not all(d == 0 for d, _ in pins_before)  # moving
    for t, cmd, pins in ticks[first_held:]:
        assert cmd.is_stopped and all(d == 0 for d, _ in pins), t  # stopped at that tick
    pup = [e for e in events(session, "behavior_start") if e["role"] == "puppeteer"]
    assert [round(e["t"], 6) for e in pup] == [0.1, 2.0]  # both touches
    assert light_at[2.0] == (0, 0, 0, 255)  # puppeteer white, on the white LED, at once


def test_sigterm_leaves_every_motor_pin_at_zero(factory: Any, tree: FakeDeviceTree) -> None:
    pixels: list[FakePixels] = []
    body = make_body(factory, tree, pixels)
    text = MOVER.format(shape="circle", direction="forward")
    sent: list[float] = []

    def kill(s: Session) -> None:
        if s.now >= 1.0 and not sent:
            assert not motor_pins_zero(factory)
            sent.append(s.now)
            os.kill(os.getpid(), signal.SIGTERM)

    session, _ = run(text, body, factory, brief_touch, extra=kill, signals=True)
    assert sent
    assert events(session, "session_end")[0]["reason"] == "sigterm"
    assert motor_pins_zero(factory)
    assert pixels[0].pixels[0] == (0, 0, 0, 0) and pixels[0].deinited
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def test_an_exception_in_a_behaviour_leaves_every_motor_pin_at_zero(
    factory: Any, tree: FakeDeviceTree, monkeypatch: pytest.MonkeyPatch
) -> None:
    body = make_body(factory, tree, [])
    original = Move.sample

    def broken(self: Move, t: float, ctx: Any) -> Any:
        if t > 1.0:
            raise ZeroDivisionError("a behaviour bug")
        return original(self, t, ctx)

    monkeypatch.setattr(Move, "sample", broken)
    seen_moving: list[bool] = []

    def watch(s: Session) -> None:
        seen_moving.append(not motor_pins_zero(factory))

    with pytest.raises(ZeroDivisionError):
        run(
            MOVER.format(shape="spikes", direction="forward"),
            body,
            factory,
            brief_touch,
            extra=watch,
        )
    assert any(seen_moving)
    assert motor_pins_zero(factory)
