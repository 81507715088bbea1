"""Lights safe for children's eyes: flashing faster than three times a second, brightly.

WCAG 2.3.1 (and the broadcast guidelines it follows, Ofcom's and ITU-R BT.1702) takes
more than three flashes in any one second as the threshold beyond which a flashing light
can trigger a seizure in a photosensitive person. A flash there is a pair of opposite
changes of at least 10 % of the maximum relative luminance (the darker below 0.8), or of
a saturated red. A blink repeats one change toward its colour and back (to its end colour,
or to black for the fading kinds) per repetition, so it flashes ``1 / seconds`` times a
second when it repeats, is bright enough, and the two states differ that much.
"""

from __future__ import annotations

import math

from yolo_robot.behaviors.base import Behavior
from yolo_robot.behaviors.light import Blink
from yolo_robot.color import BLACK, Brightness, Color, LightState

__all__ = ["BRIGHT", "MAX_FLASHES_PER_SECOND", "flash_rate", "flash_warnings"]

#: More flashes a second than this warn (WCAG 2.3.1's "three flashes").
MAX_FLASHES_PER_SECOND = 3.0
#: A blink at this brightness or more counts as bright (the "medium" and "high" levels):
#: on the robot's LED jewel, a child's eyes a few centimetres away, "low" is dim.
BRIGHT = float(Brightness.MEDIUM)
#: WCAG's general flash: a change of this fraction of the maximum relative luminance.
LUMINANCE_STEP = 0.1
_FADING = ("ease_out", "ease_in_out")
#: The shortest repetition that flashes slowly enough, in hundredths (what a warning advises).
SAFE_SECONDS = math.ceil(100 / MAX_FLASHES_PER_SECOND) / 100


def _linear(c: float) -> float:
    return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4


def relative_luminance(rgb: tuple[float, float, float]) -> float:
    """WCAG's relative luminance of an emitted sRGB light (0 black – 1 white)."""
    r, g, b = (_linear(c) for c in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def _saturated_red(rgb: tuple[float, float, float]) -> bool:
    total = sum(rgb)
    return total > 0 and rgb[0] / total >= 0.8


def flash_rate(blink: Blink) -> float:
    """Flashes a second of a blink that flashes brightly, else 0."""
    if blink.repetitions == 1 or blink.brightness < BRIGHT:
        return 0.0
    other: Color = BLACK if blink.kind in _FADING else blink.end_color
    lit = LightState(blink.color, blink.brightness).emitted()
    dark = LightState(other, blink.brightness).emitted()
    la, lb = relative_luminance(lit), relative_luminance(dark)
    general = abs(la - lb) >= LUMINANCE_STEP and min(la, lb) < 0.8
    red = (_saturated_red(lit) or _saturated_red(dark)) and lit != dark
    return 1.0 / blink.seconds if general or red else 0.0


def flash_warnings(behavior: Behavior, path: str) -> list[str]:
    """A warning for each part of ``behavior`` flashing brightly more than three times a
    second, at its key path in a character file (``general.hello.blink``)."""
    blinks = [p for p in behavior.parts if isinstance(p, Blink)]
    out = []
    for i, b in enumerate(blinks):
        rate = flash_rate(b)
        if rate > MAX_FLASHES_PER_SECOND:
            where = f"{path}.blink" if len(blinks) == 1 else f"{path}.blink[{i}]"
            out.append(
                f"{where}: flashes {rate:.3g} times a second at a bright level; more than "
                f"{MAX_FLASHES_PER_SECOND:g} can trigger seizures in photosensitive children "
                f"(WCAG 2.3.1): make seconds at least {SAFE_SECONDS:g}, "
                "the brightness low, or the two colours closer"
            )
    return out
