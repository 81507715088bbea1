"""The robot configuration file (TOML): pins, LED settings and the optical sensor choice.

The defaults are the original wiring of spec §1, so a robot built as published needs no
file at all. Every value is checked before any device is built, and all problems are
reported together with their key path (``wheels.pwm_pins[1]: ...``), so a wrong pin never
reaches the motors.

One deliberate change from the original: the LED jewel is an SK6812 *RGBW* part, so it is
driven with 4 bytes per pixel (order GRBW) and 7 pixels. The original sent 3-byte GRB
pixels to it, which is why it "misbehaved unless given more pixels than it has" (15).
And a second: the jewel's data goes to GPIO 10 (SPI MOSI), not the original's GPIO 12, so
the LEDs need no root on any Pi (rpi_ws281x on GPIO 12 maps /dev/mem); a robot wired to
GPIO 12 says so in its file (docs/robot.md, "Robots wired to GPIO 12").
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from yolo_robot.checks import (
    Invalid,
    Problems,
    boolean,
    integer,
    join,
    list_of,
    load_toml_file,
    number,
    one_of,
    text,
)
from yolo_robot.errors import ConfigError

T = TypeVar("T")

__all__ = [
    "DEFAULT_CONFIG_PATH",
    "LIGHT_DRIVERS",
    "HubConfig",
    "LightsConfig",
    "OpticalConfig",
    "RobotConfig",
    "ShapesConfig",
    "TouchConfig",
    "WheelsConfig",
    "default_config_path",
    "example_toml",
    "load_config",
    "parse_config",
    "parse_lights",
    "parse_wheels",
    "salvage_wheel_pins",
]

#: Where ``run``, ``selftest`` and the service look when no ``--config`` is given.
DEFAULT_CONFIG_PATH = Path("/etc/yolo-robot/robot.toml")

#: BCM GPIO numbers usable on the 40-pin header of every supported Pi.
_GPIO_RANGE = range(2, 28)

_PIXEL_ORDERS = ("RGB", "RBG", "GRB", "GBR", "BRG", "BGR", "RGBW", "GRBW", "BGRW", "WRGB")

_PULLS = ("up", "down", "none")


@dataclass(frozen=True, slots=True)
class TouchConfig:
    """The capacitive touch input."""

    pin: int = 16
    active_low: bool = True
    pull: str = "up"


@dataclass(frozen=True, slots=True)
class WheelsConfig:
    """The three wheels, in the order of the kinematics matrix rows."""

    pwm_pins: tuple[int, int, int] = (19, 17, 20)
    direction_pins: tuple[int, int, int] = (26, 27, 21)
    frequency: float = 20.0
    #: Flip a wheel's direction pin, for a motor wired the other way round.
    reverse: tuple[bool, bool, bool] = (False, False, False)
    #: Stop the wheels when the control loop has not driven them for this long.
    watchdog_ms: float = 200.0


#: The LED drivers (docs/robot.md, "LED drivers"): ``spi`` sends the pixels as SPI bytes on
#: MOSI (GPIO 10) through /dev/spidev0.0, on every Pi, needing only the ``spi`` group;
#: ``pin`` drives the data pin itself through Blinka's NeoPixel driver: rpi_ws281x's
#: PWM and DMA on a Pi 1-4 (which maps /dev/mem: root only), the RP1's PIO on a Pi 5.
LIGHT_DRIVERS = ("spi", "pin")

#: SPI0 on the header: MOSI carries the data; the bus also holds these while it is enabled.
SPI_MOSI = 10
SPI_BUS_PINS = {7: "CE1", 8: "CE0", 9: "MISO", 11: "SCLK"}


@dataclass(frozen=True, slots=True)
class LightsConfig:
    """The NeoPixel jewel."""

    #: The data pin: GPIO 10 (MOSI) for the ``spi`` driver, the wired pin for ``pin``.
    pin: int = SPI_MOSI
    driver: str = "spi"
    count: int = 7
    order: str = "GRBW"
    frequency: int = 800_000
    dma: int = 10
    #: A cap on all light (0–1), e.g. to save battery; the spec's levels are scaled by it.
    max_brightness: float = 1.0
    #: Drive the common part of R, G and B on the white LED (RGBW orders only).
    use_white: bool = True
    #: Refuse to run when the lights cannot start; false: a warning, and run without them.
    required: bool = False

    @property
    def has_white(self) -> bool:
        return "W" in self.order


@dataclass(frozen=True, slots=True)
class OpticalConfig:
    """Which input device is the optical sensor."""

    #: A device name (exact, else a case-insensitive part of it) or a path; "" = automatic.
    device: str = ""
    #: How often to look for the sensor again while it is missing.
    rescan_seconds: float = 1.0
    #: Take the device for ourselves so it does not also move a desktop pointer (on the
    #: desktop image the robot's sensor would otherwise move the mouse pointer).
    grab: bool = True
    #: How the sensor sits under the robot: its counts are turned into the frame the wheels
    #: drive in (the kinematics' x and y) by swapping, then inverting, axes. The defaults
    #: take the counts as they come, as the original did; set them to the way your sensor
    #: is mounted, so that echo replays the child's path the right way round (push the
    #: robot forward in the self-test: the reading should grow in x).
    swap_xy: bool = False
    invert_x: bool = False
    invert_y: bool = False

    def to_robot(self, dx: int, dy: int) -> tuple[int, int]:
        """Sensor counts → the robot's frame, as mounted."""
        if self.swap_xy:
            dx, dy = dy, dx
        return (-dx if self.invert_x else dx, -dy if self.invert_y else dy)


@dataclass(frozen=True, slots=True)
class HubConfig:
    """Join a classroom hub (docs/classroom.md): its broker URL and this robot's login."""

    url: str | None = None
    #: The file ``yolo-robot hub add-robot NAME`` wrote (relative: to the config file).
    credentials: str | None = None


@dataclass(frozen=True, slots=True)
class ShapesConfig:
    """Which shape model the robot answers with (None: the body's own, ``robot``)."""

    #: ``robot``, ``gesture`` (the shipped models) or a model file.
    model: str | None = None


@dataclass(frozen=True, slots=True)
class RobotConfig:
    """Everything the Pi body needs; ``source`` says where it came from, for messages."""

    touch: TouchConfig = field(default_factory=TouchConfig)
    wheels: WheelsConfig = field(default_factory=WheelsConfig)
    lights: LightsConfig = field(default_factory=LightsConfig)
    optical: OpticalConfig = field(default_factory=OpticalConfig)
    hub: HubConfig = field(default_factory=HubConfig)
    shapes: ShapesConfig = field(default_factory=ShapesConfig)
    source: str = "defaults"


def default_config_path() -> Path | None:
    """``$YOLO_ROBOT_CONFIG``, else the system file if it exists, else None (defaults)."""
    env = os.environ.get("YOLO_ROBOT_CONFIG")
    if env:
        return Path(env)
    return DEFAULT_CONFIG_PATH if DEFAULT_CONFIG_PATH.is_file() else None


def load_config(path: str | Path | None = None) -> RobotConfig:
    """Read and check a config file; ``None`` means `default_config_path`."""
    if path is None:
        path = default_config_path()
        if path is None:
            return RobotConfig()
    p = Path(path)
    data = load_toml_file(p, ConfigError)
    return parse_config(data, source=str(p))


class _Reader:
    """Takes values out of one table into a shared `Problems`; then flags the rest."""

    def __init__(self, table: Mapping[str, Any], path: str, problems: Problems) -> None:
        self.table = table
        self.path = path
        self.problems = problems
        self.used: list[str] = []

    def get(self, name: str, default: T, check: Callable[[Any], T]) -> T:
        self.used.append(name)
        return self.problems.get(self.table, name, self.path, check, default)

    def finish(self) -> None:
        for extra in sorted(set(self.table) - set(self.used)):
            self.problems.add(
                join(self.path, extra), f"unknown key (known: {', '.join(sorted(self.used))})"
            )


_bool = boolean


def _pin(v: Any) -> int:
    return integer(_GPIO_RANGE.start, _GPIO_RANGE.stop - 1, what="a BCM GPIO number")(v)


def _choice(choices: tuple[str, ...], upper: bool = False) -> Callable[[Any], str]:
    return one_of(choices, normalise=(lambda s: s.strip().upper()) if upper else str.strip)


def _triple(item: Callable[[Any], T]) -> Callable[[Any], tuple[T, T, T]]:
    parse = list_of(item, length=3, what="a list (one value per wheel)")

    def check(v: Any) -> tuple[T, T, T]:
        out = parse(v)
        return (out[0], out[1], out[2])

    return check


def _table(data: Mapping[str, Any], name: str, problems: Problems) -> Mapping[str, Any]:
    return problems.table(data.get(name, {}), name, f"a table ([{name}])")


def _touch(table: Mapping[str, Any], problems: Problems) -> TouchConfig:
    r = _Reader(table, "touch", problems)
    d = TouchConfig()
    touch = TouchConfig(
        pin=r.get("pin", d.pin, _pin),
        active_low=r.get("active_low", d.active_low, _bool),
        pull=r.get("pull", d.pull, _choice(_PULLS)),
    )
    r.finish()
    if touch.pull == "up" and not touch.active_low:
        problems.add("touch.pull", "'up' needs active_low = true (pulled up reads as idle)")
    if touch.pull == "down" and touch.active_low:
        problems.add("touch.pull", "'down' needs active_low = false (pulled down reads idle)")
    return touch


def _wheels(table: Mapping[str, Any], problems: Problems) -> WheelsConfig:
    r = _Reader(table, "wheels", problems)
    w = WheelsConfig()
    wheels = WheelsConfig(
        pwm_pins=r.get("pwm_pins", w.pwm_pins, _triple(_pin)),
        direction_pins=r.get("direction_pins", w.direction_pins, _triple(_pin)),
        frequency=r.get("frequency", w.frequency, number(1, 10_000)),
        reverse=r.get("reverse", w.reverse, _triple(_bool)),
        watchdog_ms=r.get("watchdog_ms", w.watchdog_ms, number(20, 5_000)),
    )
    r.finish()
    return wheels


def _lights(table: Mapping[str, Any], problems: Problems) -> LightsConfig:
    r = _Reader(table, "lights", problems)
    li = LightsConfig()
    pin = r.get("pin", li.pin, _pin)
    # A file written for a jewel wired to another pin (the original's GPIO 12) and no
    # driver keeps the driver that pin needs.
    implied = li.driver if pin == SPI_MOSI else "pin"
    lights = LightsConfig(
        pin=pin,
        driver=r.get("driver", implied, _choice(LIGHT_DRIVERS)),
        count=r.get("count", li.count, integer(1, 1024)),
        order=r.get("order", li.order, _choice(_PIXEL_ORDERS, upper=True)),
        frequency=r.get("frequency", li.frequency, integer(800_000, 800_000)),
        dma=r.get("dma", li.dma, integer(0, 14)),
        max_brightness=r.get("max_brightness", li.max_brightness, number(0, 1)),
        use_white=r.get("use_white", li.use_white, _bool),
        required=r.get("required", li.required, _bool),
    )
    r.finish()
    if lights.driver == "spi" and lights.pin != SPI_MOSI:
        problems.add(
            "lights.pin",
            f"the spi driver sends on MOSI, GPIO {SPI_MOSI}, got {lights.pin} "
            '(a jewel wired to another pin: driver = "pin", see docs/robot.md)',
        )
    if lights.dma == 5:
        # rpi_ws281x: "DMA channel 5 ... has been known to cause SD card corruption" (Pi 3).
        problems.add(
            "lights.dma", "channel 5 can corrupt the SD card (rpi_ws281x): use 10 (the default)"
        )
    return lights


def _optical(table: Mapping[str, Any], problems: Problems) -> OpticalConfig:
    r = _Reader(table, "optical", problems)
    o = OpticalConfig()
    optical = OpticalConfig(
        device=r.get("device", o.device, text(4096, strip=True)),
        rescan_seconds=r.get("rescan_seconds", o.rescan_seconds, number(0.1, 60)),
        grab=r.get("grab", o.grab, _bool),
        swap_xy=r.get("swap_xy", o.swap_xy, _bool),
        invert_x=r.get("invert_x", o.invert_x, _bool),
        invert_y=r.get("invert_y", o.invert_y, _bool),
    )
    r.finish()
    return optical


def _pin_users(
    touch: TouchConfig | None, wheels: WheelsConfig, lights: LightsConfig | None
) -> dict[int, list[str]]:
    users: dict[int, list[str]] = {}
    if touch is not None:
        users.setdefault(touch.pin, []).append("touch.pin")
    for i, p in enumerate(wheels.pwm_pins):
        users.setdefault(p, []).append(f"wheels.pwm_pins[{i}]")
    for i, p in enumerate(wheels.direction_pins):
        users.setdefault(p, []).append(f"wheels.direction_pins[{i}]")
    if lights is not None:
        users.setdefault(lights.pin, []).append("lights.pin")
        if lights.driver == "spi":
            for p, name in SPI_BUS_PINS.items():
                users.setdefault(p, []).append(f"the SPI bus's {name} (lights.driver)")
    return users


def _shared_pins(users: Mapping[int, list[str]], problems: Problems) -> None:
    """One physical pin can do one job: report each pin claimed twice, by every key using it."""
    for pin, keys in sorted(users.items()):
        if len(keys) > 1:
            problems.add(keys[0], f"GPIO {pin} is also used by {', '.join(keys[1:])}")


_SECTIONS = ("hub", "lights", "optical", "shapes", "touch", "wheels")


def parse_config(data: Mapping[str, Any], source: str = "<config>") -> RobotConfig:
    """Check a parsed TOML document; raise `ConfigError` listing every problem."""
    problems = Problems()
    for extra in sorted(set(data) - set(_SECTIONS)):
        problems.add(join("", extra), f"unknown section (known: {', '.join(_SECTIONS)})")
    touch = _touch(_table(data, "touch", problems), problems)
    wheels = _wheels(_table(data, "wheels", problems), problems)
    lights = _lights(_table(data, "lights", problems), problems)
    optical = _optical(_table(data, "optical", problems), problems)

    r = _Reader(_table(data, "hub", problems), "hub", problems)
    url: str | None = r.get("url", None, text(4096, strip=True))
    credentials: str | None = r.get("credentials", None, text(4096, strip=True))
    r.finish()
    if url is not None and not url.startswith(("mqtt://", "mqtts://")):
        problems.add("hub.url", f"expected mqtt://HOST:PORT or mqtts://HOST:PORT, got {url!r}")
    if credentials is not None and not Path(credentials).is_absolute() and source != "<config>":
        credentials = str(Path(source).parent / credentials)
    hub = HubConfig(url=url, credentials=credentials)

    r = _Reader(_table(data, "shapes", problems), "shapes", problems)
    model: str | None = r.get("model", None, text(4096, strip=True))
    r.finish()
    # A model file (a path, not a shipped model's name) relative to the config file.
    is_file = model is not None and ("/" in model or model.endswith(".npz"))
    if model and is_file and source != "<config>" and not Path(model).is_absolute():
        model = str(Path(source).parent / model)

    _shared_pins(_pin_users(touch, wheels, lights), problems)
    problems.raise_for(ConfigError, source)
    return RobotConfig(
        touch=touch,
        wheels=wheels,
        lights=lights,
        optical=optical,
        hub=hub,
        shapes=ShapesConfig(model=model),
        source=source,
    )


def parse_wheels(data: Mapping[str, Any], source: str = "<config>") -> WheelsConfig:
    """Only the ``[wheels]`` section of a document, checked as in `parse_config`:
    what ``stop-motors`` can still trust in a file broken elsewhere."""
    problems = Problems()
    wheels = _wheels(_table(data, "wheels", problems), problems)
    _shared_pins(_pin_users(None, wheels, None), problems)
    problems.raise_for(ConfigError, source)
    return wheels


def salvage_wheel_pins(data: Mapping[str, Any]) -> tuple[int, ...]:
    """The valid BCM numbers among a ``[wheels]`` section's pins when the section as a
    whole is not valid (``pwm_pins = [5, 6, 99]``): ``stop-motors`` stops those too,
    with the defaults, rather than leaving a robot's own pins driven."""
    table = data.get("wheels")
    out: list[int] = []
    for key in ("pwm_pins", "direction_pins"):
        values = table.get(key) if isinstance(table, Mapping) else None
        for v in values if isinstance(values, list) else []:
            try:
                pin = _pin(v)
            except Invalid:
                continue
            if pin not in out:
                out.append(pin)
    return tuple(out)


def parse_lights(data: Mapping[str, Any], source: str = "<config>") -> LightsConfig:
    """Only the ``[lights]`` section of a document (see `parse_wheels`)."""
    problems = Problems()
    lights = _lights(_table(data, "lights", problems), problems)
    problems.raise_for(ConfigError, source)
    return lights


def example_toml() -> str:
    """The defaults as a commented TOML file, for ``docs/robot.md`` and new robots."""
    return _EXAMPLE


_EXAMPLE = """\
# yolo-robot robot configuration (/etc/yolo-robot/robot.toml).
# Every key is optional; the values below are the defaults (the original wiring).
# Pins are BCM GPIO numbers.

[touch]
pin = 16            # capacitive touch sensor output
active_low = true   # pin low = touched
pull = "up"         # up | down | none

[wheels]
pwm_pins = [19, 17, 20]          # speed (PWM) pin of wheel 1, 2, 3
direction_pins = [26, 27, 21]    # direction pin of wheel 1, 2, 3
frequency = 20                   # PWM frequency in Hz
reverse = [false, false, false]  # flip a wheel wired the other way round
watchdog_ms = 200                # stop the wheels if the control loop stalls this long

[lights]
pin = 10            # NeoPixel data pin: 10 (MOSI) for the spi driver
driver = "spi"      # spi (any Pi, spi group) | pin (GPIO 12 etc.: root on a Pi 1-4)
count = 7           # pixels on the jewel
order = "GRBW"      # SK6812 RGBW jewel; use "GRB" for an RGB-only strip
frequency = 800000  # data rate in Hz (the only one the driver supports)
dma = 10            # DMA channel (driver "pin", Pi 1-4; never 5: it corrupts SD cards)
max_brightness = 1.0  # cap on all light, 0-1
use_white = true    # put the common part of R, G, B on the white LED
required = false    # true: do not run without working lights (false: a warning)

[optical]
device = ""         # a name or /dev/input/eventN path; "" = first mouse-like device
rescan_seconds = 1.0  # how often to look for it again while unplugged
grab = true         # keep its motion from also moving a desktop pointer
swap_xy = false     # the sensor is mounted turned by 90 degrees
invert_x = false    # its x counts backwards
invert_y = false    # its y counts the other way round

# The shape model (docs/shapes.md): robot (trained on real robot traces, the default on
# the robot), gesture (the simulator's) or a model file; --shapes-model overrides it.
# [shapes]
# model = "robot"

# Join a classroom hub (docs/classroom.md); without this table the robot plays alone.
# [hub]
# url = "mqtt://192.168.1.10:1883"   # the hub's broker (default: the one in the login file)
# credentials = "hub.toml"           # from `yolo-robot hub add-robot NAME`; relative: to here
"""
