"""Light ("blink") behaviours (spec §3) and the registry of light curves.

A light curve maps the fraction of one repetition to a light state, given the state the
lights had at the start and the target. New kinds register with ``register_light_kind``
and are then usable from Python, character files and the simulator alike.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from yolo_robot.behaviors.base import STILL, Output, SimpleBehavior, StartContext
from yolo_robot.behaviors.schema import (
    REPEAT_PARAMS,
    BehaviorKind,
    Param,
    register_behavior_kind,
)
from yolo_robot.checks import name_key, one_of
from yolo_robot.color import BLACK, Brightness, Color, LightState, parse_brightness
from yolo_robot.errors import BehaviorError

__all__ = ["BLINK", "LIGHT_KINDS", "Blink", "LightCurve", "ease_in_sine", "register_light_kind"]

#: (fraction of the repetition 0–1, start state, target state, end state) -> state
LightCurve = Callable[[float, LightState, LightState, LightState], LightState]


def ease_in_sine(f: float) -> float:
    """The original's easing: p = 1 − cos(f · π/2)."""
    return 1.0 - math.cos(min(max(f, 0.0), 1.0) * math.pi / 2.0)


def _toward(start: LightState, target: LightState, p: float) -> LightState:
    return LightState(
        start.color.lerp(target.color, p),
        start.brightness + (target.brightness - start.brightness) * min(max(p, 0.0), 1.0),
    )


def _fade_to_black(target: LightState, p: float) -> LightState:
    return LightState(target.color.lerp(BLACK, p), target.brightness)


def _instant(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    return target if f < 0.9 else end


def _linear(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    return _toward(start, target, f)


def _ease_in(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    return _toward(start, target, ease_in_sine(f))


def _ease_out(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    return _fade_to_black(target, ease_in_sine(f))


def _ease_in_out(f: float, start: LightState, target: LightState, end: LightState) -> LightState:
    if f < 0.5:
        return _toward(start, target, ease_in_sine(f / 0.5))
    return _fade_to_black(target, ease_in_sine((f - 0.5) / 0.5))


LIGHT_KINDS: dict[str, LightCurve] = {
    "instant": _instant,
    "linear": _linear,
    "ease_in": _ease_in,
    "ease_out": _ease_out,
    "ease_in_out": _ease_in_out,
}


normalise_kind = name_key


def register_light_kind(name: str, curve: LightCurve) -> None:
    """Add a light animation kind; its name is then valid in character files.

    Args:
        name: the kind's name in files (``Ease-In`` is ``ease_in``); a taken name is refused.
        curve: ``curve(fraction, start, target, end)``: the light at that fraction (0–1) of a
            repetition, from the start, target and end states.
    """
    key = normalise_kind(name)
    if key in LIGHT_KINDS:
        raise BehaviorError(f"light kind {key!r} exists already")
    LIGHT_KINDS[key] = curve


class Blink(SimpleBehavior):
    """A light animation toward a target colour at a brightness, repeated.

    The lights start each repetition from the state they showed when the behaviour
    started, and take the end colour when it finishes or is interrupted.

    Args:
        kind: the animation: ``instant``, ``linear``, ``ease_in``, ``ease_out``, ``ease_in_out`` or
            a registered kind.
        color: the target colour: a name, ``#rrggbb`` or (r, g, b) from 0 to 1.
        brightness: ``none``, ``low``, ``medium``, ``high`` or a number 0–255.
        repetitions: how many times; 0 repeats until interrupted.
        seconds: the length of one repetition.
        end_color: the colour the lights keep when it finishes or is interrupted.
        name: its name in the log; by default ``blink.KIND(COLOR)``.
    """

    def __init__(
        self,
        kind: str,
        color: Color | str | tuple[float, float, float],
        brightness: float | str = "high",
        repetitions: int = 1,
        seconds: float = 1.0,
        end_color: Color | str | tuple[float, float, float] = BLACK,
        *,
        name: str | None = None,
    ) -> None:
        v = BLINK.check(
            {
                "kind": kind,
                "color": color,
                "brightness": brightness,
                "repetitions": repetitions,
                "seconds": seconds,
                "end_color": end_color,
            }
        )
        self.kind: str = v["kind"]
        self._color: Color = v["color"]
        self._brightness: float = v["brightness"]
        self._end_color: Color = v["end_color"]
        self._curve = LIGHT_KINDS[self.kind]
        # A blink never changes once built (its colours are read-only): its states are
        # made once, not every tick.
        self._target = LightState(self._color, self._brightness)
        self._end_state = LightState(self._end_color, self._brightness)
        self._end = Output(self._end_state, STILL)
        repetitions, seconds = v["repetitions"], v["seconds"]
        super().__init__(repetitions, seconds, name)

    def default_name(self) -> str:
        return f"blink.{self.kind}({self.color})"

    @property
    def color(self) -> Color:
        return self._color

    @property
    def brightness(self) -> float:
        return self._brightness

    @property
    def end_color(self) -> Color:
        return self._end_color

    @property
    def target(self) -> LightState:
        return self._target

    @property
    def end_state(self) -> LightState:
        return self._end_state

    def sample(self, t: float, ctx: StartContext) -> Output:
        if t >= self._total:  # is_over, inline: every tick
            return self._end
        _, frac = self.split(t)
        return Output(self._curve(frac, ctx.light, self._target, self._end_state), STILL)

    def end_output(self, t: float, ctx: StartContext) -> Output:
        return self._end

    def describe(self) -> dict[str, object]:
        return BLINK.describe(self)


def color_for_file(c: Color) -> str | list[float]:
    """A colour as a character file writes it: its name, else [r, g, b]."""
    text = str(c)
    return text if not text.startswith("#") else list(c.rgb)


def brightness_for_file(level: float) -> str | float:
    """A brightness as a character file writes it: its level's name, else the number."""
    for b in Brightness:
        if float(b) == level:
            return b.name.lower()
    return level


#: The designer's hint for a colour field (the picker beside it does the rest).
COLOR_HINT = "a colour's name (red, blue, orange…) or pick one"

BLINK = register_behavior_kind(
    BehaviorKind(
        "blink",
        Blink,
        (
            Param(
                "kind",
                one_of(LIGHT_KINDS),
                label="How it lights",
                doc="the animation toward the colour",
                type="text",
                range=", ".join(LIGHT_KINDS) + " (or a registered kind)",
                hint="instant: at once; the others fade toward the colour",
                log_key="blink",
            ),
            Param(
                "color",
                Color.parse,
                label="Colour",
                doc="the colour shown",
                type="colour",
                range='a name, "#rrggbb" or [r, g, b] each 0–1',
                hint=COLOR_HINT,
                to_file=color_for_file,
                to_log=Color.hex,
            ),
            Param(
                "brightness",
                parse_brightness,
                "high",
                label="Brightness",
                doc="how bright",
                type="level or number",
                range="none, low, medium, high, or 0–255",
                to_file=brightness_for_file,
            ),
            *REPEAT_PARAMS,
            Param(
                "end_color",
                Color.parse,
                "black",
                label="Colour at the end",
                doc="the colour left when it ends or is interrupted",
                type="colour",
                range='a name, "#rrggbb" or [r, g, b] each 0–1',
                hint=COLOR_HINT,
                to_file=color_for_file,
                to_log=Color.hex,
            ),
        ),
        doc="A light animation.",
        label="Light",
        order=0,
    )
)
