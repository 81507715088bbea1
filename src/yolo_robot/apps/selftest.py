"""The guided hardware check: lights, each wheel both ways, touch, optical sensor.

Lights and wheels cannot be sensed by the robot itself, so a person watching confirms
them (or ``--yes`` records them as driven without a confirmation). Touch and push are
measured: the readings are shown live until the expected reading arrives or time runs out.
The body, the console, the clock and the sleep are passed in, so the whole procedure runs
in tests against mock pins in no real time.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from yolo_robot.body.base import Body
from yolo_robot.color import Brightness, Color, LightState
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import WheelCommand

__all__ = [
    "CheckResult",
    "Console",
    "SelftestOptions",
    "TerminalConsole",
    "format_table",
    "run_selftest",
]

COLORS: tuple[tuple[str, Color], ...] = (
    ("red", Color(1, 0, 0)),
    ("green", Color(0, 1, 0)),
    ("blue", Color(0, 0, 1)),
    ("white", Color(1, 1, 1)),
)


@dataclass(frozen=True, slots=True)
class CheckResult:
    name: str
    passed: bool
    detail: str


class Console(Protocol):
    """Where the self-test talks to the person at the robot."""

    def say(self, text: str) -> None: ...

    def live(self, text: str) -> None:
        """Show a reading that replaces the previous one (same line)."""

    def ask(self, prompt: str) -> str: ...


class TerminalConsole:
    def __init__(self) -> None:
        self._live = False

    def end_live(self) -> None:
        """End a live reading's line (before the table is printed under it)."""
        if self._live:
            print(flush=True)
            self._live = False

    def say(self, text: str) -> None:
        self.end_live()
        print(text, flush=True)

    def live(self, text: str) -> None:
        print(f"\r  {text:<60}", end="", flush=True)
        self._live = True

    def ask(self, prompt: str) -> str:
        self.end_live()
        try:
            return input(prompt)
        except EOFError:
            return ""


@dataclass(frozen=True, slots=True)
class SelftestOptions:
    #: Record lights and wheels as passed without asking (nobody is watching).
    assume_yes: bool = False
    color_seconds: float = 0.8
    wheel_seconds: float = 0.6
    wheel_duty: float = 0.5
    touch_timeout: float = 15.0
    push_timeout: float = 15.0
    #: Counts the sensor must report (|dx| + |dy| summed) for the push to pass.
    push_counts: int = 200
    poll_seconds: float = 0.05
    #: How often a spinning wheel is driven again (the session's tick at 50 Hz).
    tick_seconds: float = 0.02


class _Run:
    def __init__(
        self,
        body: Body,
        console: Console,
        options: SelftestOptions,
        clock: Callable[[], float],
        sleep: Callable[[float], None],
    ) -> None:
        self.body = body
        self.console = console
        self.o = options
        self.clock = clock
        self.sleep = sleep

    def confirm(self, question: str) -> tuple[bool, str]:
        if self.o.assume_yes:
            return True, "driven; not confirmed (--yes)"
        answer = self.console.ask(f"{question} [y/n] ").strip().lower()
        return answer in ("y", "yes"), "confirmed" if answer in ("y", "yes") else "not seen"

    def lights(self) -> CheckResult:
        problem = getattr(self.body.lights, "problem", None)
        if problem:  # optional lights that did not start: the other checks still run
            return CheckResult("lights", False, f"did not start: {problem}")
        self.console.say("Lights: red, green, blue, white.")
        try:
            for name, color in COLORS:
                self.console.live(f"lights: {name}")
                self.body.lights.show(LightState(color, float(Brightness.HIGH)))
                self.sleep(self.o.color_seconds)
            self.body.lights.off()
        except Exception as exc:  # noqa: BLE001 - a failing device is a failed check
            return CheckResult("lights", False, f"error: {exc}")
        ok, detail = self.confirm("Did the lights show red, then green, blue and white?")
        return CheckResult("lights", ok, detail)

    def wheel(self, i: int) -> CheckResult:
        name = f"wheel {i + 1}"
        try:
            for forward, word in ((True, "forwards"), (False, "backwards")):
                self.console.live(f"{name}: {word}")
                duties = tuple(self.o.wheel_duty if j == i else 0.0 for j in range(3))
                fwd = tuple(forward if j == i else False for j in range(3))
                command = WheelCommand((duties[0], duties[1], duties[2]), (fwd[0], fwd[1], fwd[2]))
                self._spin(command, self.o.wheel_seconds)
                self.body.wheels.stop()
                self.sleep(0.2)
        except Exception as exc:  # noqa: BLE001 - a failing device is a failed check
            self.body.safe_stop()
            return CheckResult(name, False, f"error: {exc}")
        ok, detail = self.confirm(f"Did {name} turn forwards, then backwards?")
        return CheckResult(name, ok, detail)

    def _spin(self, command: WheelCommand, seconds: float) -> None:
        """Drive ``command`` every tick for ``seconds``, as the session does: that feeds the
        wheel watchdog (which stops wheels not driven for 0.2 s) and lets a reversal finish
        its wait at 0 before the direction flips."""
        end = self.clock() + seconds
        while True:
            self.body.wheels.drive(command)
            left = end - self.clock()
            if left <= 0:
                return
            self.sleep(min(self.o.tick_seconds, left))

    def touch(self) -> CheckResult:
        self.console.say("Touch: hold the robot, then let go.")
        end = self.clock() + self.o.touch_timeout
        seen = False
        while (now := self.clock()) < end:
            held = self.body.touch.is_touched()
            seen = seen or held
            self.console.live(f"touch: {'HELD' if held else 'not held'}  ({end - now:4.1f} s left)")
            if seen and not held:
                return CheckResult("touch", True, "touched and released")
            self.sleep(self.o.poll_seconds)
        if seen:
            return CheckResult("touch", False, "touched but never released")
        return CheckResult("touch", False, f"no touch in {self.o.touch_timeout:g} s")

    def optical(self) -> list[CheckResult]:
        sensor = self.body.optical
        if not sensor.available:
            return [
                CheckResult("optical sensor", False, "not found (see the log above)"),
                CheckResult("push", False, "no sensor"),
            ]
        label = getattr(sensor, "device_name", None) or "found"
        found = CheckResult("optical sensor", True, str(label))
        sensor.read_motion()  # drop what was queued before the question
        self.console.say("Push: move the robot along the floor.")
        end = self.clock() + self.o.push_timeout
        x = y = travelled = 0
        while (now := self.clock()) < end:
            dx, dy = sensor.read_motion()
            x, y, travelled = x + dx, y + dy, travelled + abs(dx) + abs(dy)
            self.console.live(
                f"optical: x={x:6d} y={y:6d} moved {travelled:5d}/{self.o.push_counts}"
                f"  ({end - now:4.1f} s left)"
            )
            if travelled >= self.o.push_counts:
                return [found, CheckResult("push", True, f"{travelled} counts")]
            if not sensor.available:
                return [found, CheckResult("push", False, "sensor lost during the test")]
            self.sleep(self.o.poll_seconds)
        return [found, CheckResult("push", False, f"only {travelled} counts")]


def run_selftest(
    body: Body,
    console: Console,
    options: SelftestOptions | None = None,
    *,
    clock: Callable[[], float] = time.monotonic,
    sleep: Callable[[float], None] = time.sleep,
) -> list[CheckResult]:
    """Open the body, run every check, always stop and close it; return the results."""
    o = options or SelftestOptions()
    r = _Run(body, console, o, clock, sleep)
    try:
        body.open()
    except HardwareError as exc:
        return [CheckResult("hardware", False, str(exc))]
    results: list[CheckResult] = []
    try:
        results.append(r.lights())
        if not o.assume_yes:
            console.ask("Lift the robot so its wheels turn freely, then press Enter. ")
        results.extend(r.wheel(i) for i in range(3))
        results.append(r.touch())
        results.extend(r.optical())
    finally:
        body.close()
    return results


def format_table(results: list[CheckResult]) -> str:
    width = max([len(r.name) for r in results] + [5])
    lines = [f"{'check':<{width}}  result  detail", f"{'-' * width}  ------  ------"]
    for r in results:
        lines.append(f"{r.name:<{width}}  {'PASS' if r.passed else 'FAIL':<6}  {r.detail}")
    passed = sum(r.passed for r in results)
    verdict = "all checks passed" if passed == len(results) else "SOME CHECKS FAILED"
    lines.append(f"self-test: {passed} of {len(results)} checks passed; {verdict}")
    return "\n".join(lines)
