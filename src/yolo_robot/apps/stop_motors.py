"""``yolo-robot stop-motors``: claim the motor pins, drive them to 0, leave them pulled down,
blank the lights. What systemd runs after the robot's process ends (``ExecStopPost``).

It must stop whatever else is wrong, and start quickly on a Pi Zero 2, so it imports only
what stopping needs (the config reader, gpiozero, the two drivers): not the command-line
of every other command, not the engine. ``python -m yolo_robot.apps.stop_motors`` and
``yolo-robot stop-motors`` both come straight here (see ``apps/cli.py``).
"""

from __future__ import annotations

import argparse
import logging
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from yolo_robot.checks import Invalid, load_toml_file, parse_toml, read_text
from yolo_robot.errors import ConfigError

if TYPE_CHECKING:  # the config reader is imported when stopping, not for `--help`
    from yolo_robot.body.config import LightsConfig, WheelsConfig

T = TypeVar("T")

__all__ = ["DESCRIPTION", "Pins", "main", "resolve_pins", "stop_motors"]

#: ``stop-motors --help``, both ways in (here and ``yolo-robot``'s parser, apps/robot_cli.py).
DESCRIPTION = (
    "Set every motor pin to 0 (then pulled down) and blank the lights; safe after a crash. "
    "What systemd runs after the robot's process ends (ExecStopPost). The pins: those the "
    "robot recorded claiming (in $RUNTIME_DIRECTORY), else the config's, else the [wheels] "
    "section of a damaged config if that section alone is valid, else the defaults and the "
    "valid pins that section names; it says which. Exit 1 if the motors could not be "
    "stopped, or the pins came from a damaged config or the defaults."
)

log = logging.getLogger("yolo_robot.robot")


@dataclass(frozen=True, slots=True)
class Pins:
    """What to stop, where that came from (said), and what was wrong on the way (said after
    stopping; ``trusted`` False when the pins may not be the ones the robot drove)."""

    wheels: WheelsConfig
    lights: LightsConfig
    source: str
    problems: tuple[str, ...] = ()
    trusted: bool = True
    #: Pins stopped as well: the valid ones of a damaged [wheels] section that is not
    #: valid as a whole (the defaults are stopped too: one of them may be wrong).
    also: tuple[int, ...] = ()


def _why(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def _section_alone(path: Path, name: str) -> dict[str, Any]:
    """The ``[name]`` table of a file whose TOML as a whole does not parse, parsed alone:
    its header line up to the next table header."""
    lines = read_text(path).splitlines()
    header = re.compile(rf"\s*\[\s*{name}\s*\]\s*(#.*)?$")
    starts = [i for i, line in enumerate(lines) if header.match(line)]
    if len(starts) != 1:
        raise ConfigError(str(path), [f"no single [{name}] section to read alone"])
    body = []
    for line in lines[starts[0] + 1 :]:
        if line.lstrip().startswith("["):
            break
        body.append(line)
    try:
        return {name: parse_toml("\n".join(body))}
    except Invalid as exc:
        raise ConfigError(str(path), [f"[{name}]: {exc}"]) from None


def _raw_section(path: Path, name: str) -> Mapping[str, Any]:
    """The document holding ``[name]`` of a damaged config, as TOML (that section alone
    when the file as a whole does not parse)."""
    try:
        return load_toml_file(path, ConfigError)
    except ConfigError:
        return _section_alone(path, name)


def _section(path: Path, name: str, parse: Callable[[Any, str], T]) -> T:
    """One section of a damaged config, if that section alone is valid."""
    return parse(_raw_section(path, name), str(path))


def _salvaged(path: Path) -> tuple[int, ...]:
    """The valid pins of a damaged [wheels] section (none when it cannot be read)."""
    from yolo_robot.body.config import salvage_wheel_pins

    try:
        return salvage_wheel_pins(_raw_section(path, "wheels"))
    except Exception:  # noqa: BLE001 - the defaults are stopped anyway
        return ()


def resolve_pins(config_path: str | None, runtime: Path | None) -> Pins:
    """The pins to stop, the most certain first. Never raises: any error falls back (not
    UTF-8, nested too deep, absurd numbers, a bug in a reader)."""
    from yolo_robot.body.claimed import claimed_path, read_claimed
    from yolo_robot.body.config import (
        LightsConfig,
        WheelsConfig,
        default_config_path,
        load_config,
        parse_lights,
        parse_wheels,
    )

    problems: list[str] = []
    if runtime is not None:
        try:
            claimed = read_claimed(runtime)
        except Exception as exc:  # noqa: BLE001 - stopping matters more than the reason
            problems.append(f"the record of the claimed pins could not be read ({_why(exc)})")
        else:
            if claimed is not None:
                where = claimed_path(runtime)
                return Pins(*claimed, source=f"the pins the robot claimed, {where}")
    try:
        config = load_config(config_path)
    except Exception as exc:  # noqa: BLE001 - stopping matters more than the reason
        problems.append(f"the robot config could not be read ({_why(exc)})")
    else:
        source = "the default pins" if config.source == "defaults" else config.source
        return Pins(config.wheels, config.lights, source=source, problems=tuple(problems))
    path = Path(config_path) if config_path is not None else default_config_path()
    if path is not None:
        try:
            wheels = _section(path, "wheels", parse_wheels)
        except Exception as exc:  # noqa: BLE001
            problems.append(f"its [wheels] section is not valid alone either ({_why(exc)})")
        else:
            try:
                lights = _section(path, "lights", parse_lights)
            except Exception:  # noqa: BLE001 - the default light pin; the wheels matter
                lights = LightsConfig()
            return Pins(
                wheels,
                lights,
                source=f"the pins in the [wheels] section of the damaged config, {path}",
                problems=tuple(problems),
                trusted=False,
            )
    defaults = WheelsConfig()
    known = (*defaults.pwm_pins, *defaults.direction_pins)
    also = tuple(p for p in _salvaged(path) if p not in known) if path is not None else ()
    return Pins(
        defaults,
        LightsConfig(),
        source="the default pins",
        problems=tuple(problems),
        trusted=False,
        also=also,
    )


def _gpio(pins: tuple[int, ...]) -> str:
    return ", ".join(str(p) for p in pins)


def stop_motors(
    config_path: str | None,
    *,
    runtime: Path | None = None,
    pin_factory: Any = None,
    pixels_factory: Callable[[Any], Any] | None = None,
) -> int:
    """0: the motors were stopped, on pins the robot claimed or a valid config names. 1: they
    could not be, or the pins came from a damaged config's [wheels] or the defaults (which
    may not be the ones the robot uses). ``runtime``: where the robot recorded its pins."""
    from yolo_robot.body.pi.gpio import GpioWheels
    from yolo_robot.body.pi.lights import NeoPixelLights

    pins = resolve_pins(config_path, runtime)
    code = 0
    wheels = GpioWheels(pins.wheels, pin_factory=pin_factory)
    try:
        wheels.open()
        wheels.stop()
        w = pins.wheels
        print(
            f"motors stopped ({pins.source}): speed GPIO {_gpio(w.pwm_pins)}, "
            f"direction GPIO {_gpio(w.direction_pins)}",
            flush=True,
        )
    except Exception as exc:  # noqa: BLE001 - report, then still try the lights
        print(f"yolo-robot: could not stop the motors: {exc}", file=sys.stderr, flush=True)
        code = 1
    finally:
        wheels.close()
    if pins.also:
        from yolo_robot.body.pi.gpio import stop_pins

        try:
            stop_pins(wheels.factory(), pins.also)
            print(
                f"also stopped GPIO {_gpio(pins.also)}: the valid pins of the damaged "
                "[wheels] section",
                flush=True,
            )
        except Exception as exc:  # noqa: BLE001 - report, then still try the lights
            print(f"yolo-robot: could not stop GPIO {_gpio(pins.also)}: {exc}", file=sys.stderr)
            code = 1
    lights = NeoPixelLights(pins.lights, pixels_factory=pixels_factory)
    try:
        lights.open()  # opening blanks them
        print(f"lights off (GPIO {pins.lights.pin})", flush=True)
    except Exception as exc:  # noqa: BLE001 - the motors matter more; say it and go on
        print(f"yolo-robot: could not blank the lights: {exc}", file=sys.stderr, flush=True)
    finally:
        lights.close()
    for problem in pins.problems:  # said after stopping, never before
        print(f"yolo-robot: {problem}", file=sys.stderr, flush=True)
    if not pins.trusted:
        print(
            f"yolo-robot: {pins.source} were stopped instead, which may not be the ones the "
            "robot used: fix the file and run stop-motors again",
            file=sys.stderr,
            flush=True,
        )
        code = 1
    return code


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options, both ways in (here and ``yolo-robot``'s parser, apps/robot_cli.py)."""
    p.add_argument("--config", default=None, help="robot config file")
    p.add_argument(
        "--runtime-dir",
        type=Path,
        default=None,
        help="where the robot recorded the pins it claimed (default: $RUNTIME_DIRECTORY, "
        "which systemd sets for the service)",
    )


def runtime_of(args: argparse.Namespace) -> Path | None:
    """``--runtime-dir``, else the service's runtime directory."""
    from yolo_robot.body.claimed import runtime_dir

    given: Path | None = getattr(args, "runtime_dir", None)
    return given if given is not None else runtime_dir()


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="yolo-robot stop-motors",
        description=DESCRIPTION,
    )
    add_arguments(parser)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="yolo-robot: %(levelname)s: %(message)s")
    return stop_motors(args.config, runtime=runtime_of(args))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
