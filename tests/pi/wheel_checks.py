"""A tick-by-tick watcher of the motor pins: no wheel is ever reversed while it turns."""

from __future__ import annotations

import math
from typing import Any

from yolo_robot.body.config import WheelsConfig
from yolo_robot.body.pi.fakes import mock_wheel_pins
from yolo_robot.kinematics import WheelCommand


class ReversalWatcher:
    """Call ``tick(t, command)`` after each drive; it asserts, for every wheel:

    - a direction pin that flipped since the previous tick had duty 0 at that tick, and
      its duty had been 0 for at least one PWM period (lgpio finishes the running cycle);
    - otherwise the pins show the command, except that a wheel waiting to reverse shows
      duty 0, for at most ``ceil(period / tick) + 1`` ticks.
    """

    def __init__(self, factory: Any, config: WheelsConfig | None = None, rate: float = 50.0):
        self.factory = factory
        self.config = config or WheelsConfig()
        self.period = 1.0 / self.config.frequency
        self.max_hold = math.ceil(self.period * rate) + 1
        self.prev: list[tuple[float, bool]] | None = None
        self.zero_at = [-math.inf] * 3
        self.holds = [0, 0, 0]
        self.flips = 0
        self.held_ticks = 0

    def tick(self, t: float, command: WheelCommand | None = None) -> None:
        pins = mock_wheel_pins(self.factory, self.config)
        for i, (duty, high) in enumerate(pins):
            if self.prev is not None:
                was_duty, was_high = self.prev[i]
                if high != was_high:
                    assert was_duty == 0, f"wheel {i + 1} reversed while turning at t={t}"
                    assert t - self.zero_at[i] >= self.period - 1e-9, (
                        f"wheel {i + 1} reversed {t - self.zero_at[i]:.3f} s after its duty "
                        f"went to 0 (a PWM period is {self.period} s), t={t}"
                    )
                    self.flips += 1
                if was_duty > 0 and duty == 0:
                    self.zero_at[i] = t
            if command is not None:
                want = min(max(command.duties[i], 0.0), 1.0)
                want_high = command.forward[i] != self.config.reverse[i]
                if want == 0 or high == want_high:
                    assert abs(duty - want) < 1e-9, (i, t, duty, want)
                    self.holds[i] = 0
                else:  # waiting to reverse: off meanwhile
                    assert duty == 0, (i, t, duty)
                    self.holds[i] += 1
                    self.held_ticks += 1
                    assert self.holds[i] <= self.max_hold, (i, t, self.holds[i])
        self.prev = pins
