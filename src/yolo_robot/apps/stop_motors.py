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
import sys
from collections.abc import Callable, Sequence
from typing import Any

__all__ = ["DESCRIPTION", "main", "stop_motors"]

#: ``stop-motors --help``, both ways in (here and ``yolo-robot``'s parser, apps/robot_cli.py).
DESCRIPTION = (
    "Set every motor pin to 0 (then pulled down) and blank the lights; safe after a crash. "
    "What systemd runs after the robot's process ends (ExecStopPost); exit 1 if the motors "
    "could not be stopped or the config could not be read (the default pins were stopped)."
)

log = logging.getLogger("yolo_robot.robot")


def _config(path: str | None) -> tuple[Any, str | None]:
    """The config, or the default wiring and what was wrong with the file.

    Any error at all falls back (not UTF-8, nested too deep, absurd numbers, a bug in the
    reader): a broken file must never keep the motors running.
    """
    from yolo_robot.body.config import RobotConfig, load_config

    try:
        return load_config(path), None
    except Exception as exc:  # noqa: BLE001 - stopping matters more than the reason
        return RobotConfig(), f"{type(exc).__name__}: {exc}"


def stop_motors(
    config_path: str | None,
    *,
    pin_factory: Any = None,
    pixels_factory: Callable[[Any], Any] | None = None,
) -> int:
    """0: the motors were stopped. 1: they could not be, or the config could not be read
    (then the default pins were stopped, which may not be the ones the robot uses)."""
    from yolo_robot.body.pi.gpio import GpioWheels
    from yolo_robot.body.pi.lights import NeoPixelLights

    config, problem = _config(config_path)
    code = 0
    wheels = GpioWheels(config.wheels, pin_factory=pin_factory)
    try:
        wheels.open()
        wheels.stop()
        print("motors stopped" + (" (the default pins)" if problem else ""), flush=True)
    except Exception as exc:  # noqa: BLE001 - report, then still try the lights
        print(f"yolo-robot: could not stop the motors: {exc}", file=sys.stderr, flush=True)
        code = 1
    finally:
        wheels.close()
    lights = NeoPixelLights(config.lights, pixels_factory=pixels_factory)
    try:
        lights.open()  # opening blanks them
        print("lights off", flush=True)
    except Exception as exc:  # noqa: BLE001 - the motors matter more; say it and go on
        print(f"yolo-robot: could not blank the lights: {exc}", file=sys.stderr, flush=True)
    finally:
        lights.close()
    if problem is not None:  # said after stopping, never before
        print(
            f"yolo-robot: the robot config could not be read ({problem}); the default pins "
            "were stopped instead: fix the file and run stop-motors again",
            file=sys.stderr,
            flush=True,
        )
        code = 1
    return code


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=None, help="robot config file")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="yolo-robot stop-motors",
        description=DESCRIPTION,
    )
    add_arguments(parser)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="yolo-robot: %(levelname)s: %(message)s")
    return stop_motors(args.config)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
