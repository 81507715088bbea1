"""Colours and brightness levels of the LED jewel.

A colour is RGB with each channel 0–1 (as in the original, which used the ``colour``
package); brightness is 0–255 as on the NeoPixel driver. What the jewel emits is the colour
scaled by brightness/255; keeping both lets behaviours interpolate each as the spec says.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import IntEnum

from yolo_robot.checks import show

__all__ = ["BLACK", "WHITE", "Brightness", "Color", "LightState", "parse_brightness"]


class Brightness(IntEnum):
    """The spec's brightness levels (of 255)."""

    NONE = 0
    LOW = 120
    MEDIUM = 180
    HIGH = 255


NAMED_COLORS: dict[str, tuple[float, float, float]] = {
    "black": (0.0, 0.0, 0.0),
    "white": (1.0, 1.0, 1.0),
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
    "cyan": (0.0, 1.0, 1.0),
    "magenta": (1.0, 0.0, 1.0),
    "orange": (1.0, 0.4, 0.0),
    "purple": (0.5, 0.0, 0.5),
    "pink": (1.0, 0.4, 0.6),
    "grey": (0.5, 0.5, 0.5),
    "gray": (0.5, 0.5, 0.5),
}

_HEX = re.compile(r"^#?([0-9a-fA-F]{6})$")


@dataclass(frozen=True, slots=True)
class Color:
    """An RGB colour, each channel in 0–1.

    Args:
        red: red, 0–1.
        green: green, 0–1.
        blue: blue, 0–1.
    """

    red: float
    green: float
    blue: float

    def __post_init__(self) -> None:
        for name in ("red", "green", "blue"):
            v = getattr(self, name)
            if not isinstance(v, int | float) or isinstance(v, bool) or v != v:  # noqa: PLR0124 - NaN
                raise ValueError(f"colour channel {name} must be a number, got {show(v)}")
            if not 0.0 <= v <= 1.0:  # compared before float(): 10**400 is out of range
                raise ValueError(f"colour channel {name} must be within 0–1, got {show(v)}")
            object.__setattr__(self, name, float(v))

    @classmethod
    def _trusted(cls, red: float, green: float, blue: float) -> Color:
        """Build without validation, for results of arithmetic on valid colours (hot path)."""
        c = object.__new__(cls)
        object.__setattr__(c, "red", red)
        object.__setattr__(c, "green", green)
        object.__setattr__(c, "blue", blue)
        return c

    @property
    def rgb(self) -> tuple[float, float, float]:
        return (self.red, self.green, self.blue)

    @classmethod
    def parse(cls, value: object) -> Color:
        """A colour from a name, ``#rrggbb`` hex, a 3-sequence of 0–1 numbers, or a Color.

        Args:
            value: a colour name (``orange``), ``#rrggbb``, (r, g, b) or a Color.
        """
        if isinstance(value, Color):
            return value
        if isinstance(value, str):
            key = value.strip().lower()
            if key in NAMED_COLORS:
                return cls(*NAMED_COLORS[key])
            m = _HEX.fullmatch(key)
            if m:
                h = m.group(1)
                return cls(int(h[0:2], 16) / 255, int(h[2:4], 16) / 255, int(h[4:6], 16) / 255)
            raise ValueError(
                f"{show(value)} is not a colour: use a name ({', '.join(sorted(NAMED_COLORS))}), "
                "'#rrggbb', or [r, g, b] with each 0–1"
            )
        if isinstance(value, list | tuple):
            if len(value) != 3:
                raise ValueError(f"an RGB colour has 3 channels, got {len(value)}")
            r, g, b = value
            return cls(r, g, b)
        raise ValueError(f"{show(value)} is not a colour")

    def lerp(self, other: Color, p: float) -> Color:
        """The colour a fraction ``p`` of the way from this one to ``other``.

        Args:
            other: the colour to go toward.
            p: the fraction of the way, 0–1.
        """
        q = min(max(p, 0.0), 1.0)
        return Color._trusted(
            self.red + (other.red - self.red) * q,
            self.green + (other.green - self.green) * q,
            self.blue + (other.blue - self.blue) * q,
        )

    def scaled(self, factor: float) -> Color:
        """This colour dimmed by ``factor``.

        Args:
            factor: what each channel is multiplied by, clipped to 0–1.
        """
        f = min(max(factor, 0.0), 1.0)
        return Color._trusted(self.red * f, self.green * f, self.blue * f)

    def hex(self) -> str:
        return "#" + "".join(f"{round(c * 255):02x}" for c in self.rgb)

    def __str__(self) -> str:
        for name, rgb in NAMED_COLORS.items():
            if rgb == self.rgb:
                return name
        return self.hex()


BLACK = Color(0.0, 0.0, 0.0)
WHITE = Color(1.0, 1.0, 1.0)


def parse_brightness(value: object) -> float:
    """A brightness from a level name (none, low, medium, high) or a number 0–255."""
    if isinstance(value, Brightness):
        return float(value)
    if isinstance(value, str):
        try:
            return float(Brightness[value.strip().upper()])
        except KeyError:
            raise ValueError(
                f"{show(value)} is not a brightness: use none, low, medium, high or 0–255"
            ) from None
    if isinstance(value, int | float) and not isinstance(value, bool):
        if 0 <= value <= 255:  # NaN fails this too; no float() of a huge int before it
            return float(value)
        raise ValueError(f"brightness must be within 0–255, got {show(value)}")
    raise ValueError(f"{show(value)} is not a brightness")


@dataclass(frozen=True, slots=True)
class LightState:
    """What the jewel shows: one colour for all pixels, and a brightness 0–255.

    Args:
        color: the colour of every pixel.
        brightness: the brightness, 0–255.
    """

    color: Color = BLACK
    brightness: float = 0.0

    def emitted(self) -> tuple[float, float, float]:
        """The light actually emitted, each channel 0–1 (colour × brightness/255)."""
        k = self.brightness / 255.0
        return (self.color.red * k, self.color.green * k, self.color.blue * k)

    @property
    def is_off(self) -> bool:
        return self.brightness <= 0.0 or self.color == BLACK

    def as_json(self) -> dict[str, str | float]:
        """Colour, brightness and the emitted light as the web panel and replays show them."""
        emitted = "#" + "".join(f"{min(255, max(0, round(c * 255))):02x}" for c in self.emitted())
        return {
            "color": self.color.hex(),
            "brightness": round(self.brightness, 1),
            "emitted": emitted,
        }


OFF = LightState(BLACK, 0.0)
