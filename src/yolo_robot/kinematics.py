"""Kinematics of the three omni wheels (spec §1): arithmetic, shared by every layer.

It sits below the behaviours (which clip speeds and turn paths into motions with it) and
the bodies (which turn motions into wheel duties), so neither needs the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["MAX_SPEED", "STOP", "T", "WheelCommand", "body_velocity", "wheel_command"]

#: The original's wheel matrix: forces F = T · [y, x, w].
T: tuple[tuple[float, float, float], ...] = (
    (0.333, -0.577, 0.333),
    (-0.667, 0.000, 0.333),
    (0.333, 0.577, 0.333),
)

#: Speeds are percent of full duty, clipped to this (the original never drives harder).
MAX_SPEED = 90.0


@dataclass(frozen=True, slots=True)
class WheelCommand:
    """What the three wheels are told: PWM duty 0–1 and direction pin level, per wheel."""

    duties: tuple[float, float, float] = (0.0, 0.0, 0.0)
    forward: tuple[bool, bool, bool] = (False, False, False)

    @property
    def is_stopped(self) -> bool:
        return not any(self.duties)  # asked every tick: no generator (NaN is not stopped)

    def signed(self) -> tuple[float, float, float]:
        """Duty with the direction as sign: what each wheel actually pushes."""
        (a, b, c), (fa, fb, fc) = self.duties, self.forward  # every tick: no generator
        return (a if fa else -a, b if fb else -b, c if fc else -c)


STOP = WheelCommand()


def clip_speed(speed: float) -> float:
    """Speed in percent, clipped to 0–90 as the original does."""
    if not math.isfinite(speed):
        return 0.0
    return min(max(speed, 0.0), MAX_SPEED)


def wheel_command(x: float, y: float, speed: float, w: float = 0.0) -> WheelCommand:
    """Duty cycles and direction pins for motion (x, y), rotation w, at ``speed`` percent.

    Each duty is ``|F_i| / max_j |F_j| * speed``: the direction sets the ratio between the
    wheels, the speed sets how hard the strongest wheel pushes.
    """
    s = clip_speed(speed) / 100.0
    if s == 0.0:
        return STOP
    (a, b, c), (d, e, f), (g, h, i) = T
    f0 = a * y + b * x + c * w
    f1 = d * y + e * x + f * w
    f2 = g * y + h * x + i * w
    peak = max(abs(f0), abs(f1), abs(f2))
    if peak < 1e-12:
        return STOP
    k = s / peak
    return WheelCommand((abs(f0) * k, abs(f1) * k, abs(f2) * k), (f0 > 0, f1 > 0, f2 > 0))


def _inverse() -> tuple[tuple[float, ...], ...]:
    (a, b, c), (d, e, f), (g, h, i) = T
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    inv = (
        ((e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det),
        ((f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det),
        ((d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det),
    )
    return inv


_T_INV = _inverse()


def body_velocity(cmd: WheelCommand, wheel_speed: float) -> tuple[float, float, float]:
    """The body motion (vx, vy, w) that a wheel command produces.

    ``wheel_speed`` is a wheel's floor speed at full duty; the inverse of T turns the three
    wheel pushes back into the motion of the body (used by the simulator).
    """
    f = tuple(s * wheel_speed for s in cmd.signed())
    y, x, w = (sum(_T_INV[i][j] * f[j] for j in range(3)) for i in range(3))
    return (x, y, w)
