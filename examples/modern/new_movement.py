"""Add a behaviour kind: a new movement and a new light animation, then use them.

A movement is a function of the StartContext that returns the direction vectors of one
repetition; a light kind is a curve from (fraction of the repetition, start, target, end
state) to a light state. Once registered, their names are valid in Python, in character
files and in the simulator, and the planner plays them like any other behaviour.

Run it:  python examples/modern/new_movement.py
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from yolo_robot import (
    LIGHT_KINDS,
    MOVEMENTS,
    LightState,
    StartContext,
    load_character_text,
    register_light_kind,
    register_movement,
    simulate,
)


def triangle(ctx: StartContext) -> Sequence[tuple[float, float]]:
    """Three sides of an equilateral triangle: a closed figure the original lacked."""
    return [(math.cos(a), math.sin(a)) for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]


def strobe(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    """Four flashes per repetition."""
    return target if (f * 8) % 2 < 1 else end


if "triangle" not in MOVEMENTS:
    register_movement("triangle", triangle)
if "strobe" not in LIGHT_KINDS:
    register_light_kind("strobe", strobe)

SPINNER = """
name = "Spinner"

[general.hello]
blink = { kind = "strobe", color = "yellow", brightness = "high", repetitions = 1, seconds = 2.0 }

[creativity.rising_action]
minutes = 2.0
technique = "mirror"

[creativity.rising_action.responses.every]
move = { shape = "triangle", speed = 60, direction = "forward", repetitions = 2, seconds = 3.0 }
blink = { kind = "strobe", color = "yellow", brightness = "high", repetitions = 2, seconds = 3.0 }
"""

spinner = load_character_text(SPINNER, "spinner.toml")

if __name__ == "__main__":
    ran = simulate(spinner, "football", seed=1, quiet=False)
    print(f"{spinner.name}: {ran.result.reason}; drove {len(ran.world.trail)} trail points")
