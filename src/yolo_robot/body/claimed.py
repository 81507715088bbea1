"""The pins the running robot claimed, recorded in its runtime directory for ``stop-motors``.

After a crash, ``stop-motors`` (systemd's ``ExecStopPost``) must stop the wheels the robot
really drove, even when the config file has since been damaged or edited. So the body
writes the wheel and light settings it is about to claim into ``$RUNTIME_DIRECTORY`` (set
by systemd from ``RuntimeDirectory=``; systemd removes that directory only after
``ExecStopPost`` has run, in ``service_enter_dead``), as a TOML file with the config file's
own ``[wheels]`` and ``[lights]`` tables, read back by the config's own section parsers.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from yolo_robot.body.config import LightsConfig, WheelsConfig, parse_lights, parse_wheels
from yolo_robot.checks import load_toml_file
from yolo_robot.errors import ConfigError

__all__ = ["CLAIMED_FILE", "claimed_path", "read_claimed", "runtime_dir", "write_claimed"]

#: The record's name inside the runtime directory.
CLAIMED_FILE = "claimed-pins.toml"


def runtime_dir() -> Path | None:
    """The service's runtime directory (the first of ``$RUNTIME_DIRECTORY``), or None."""
    first = os.environ.get("RUNTIME_DIRECTORY", "").split(":")[0]
    return Path(first) if first else None


def claimed_path(directory: Path) -> Path:
    return directory / CLAIMED_FILE


def write_claimed(directory: Path, wheels: WheelsConfig, lights: LightsConfig) -> Path:
    """Write the record atomically (a reader never sees half a file); return its path."""
    import tomli_w

    def table(section: WheelsConfig | LightsConfig) -> dict[str, object]:
        return {
            k: list(v) if isinstance(v, tuple) else v
            for k, v in dataclasses.asdict(section).items()
        }

    text = "# The pins the running robot claimed: what stop-motors stops first.\n" + tomli_w.dumps(
        {"wheels": table(wheels), "lights": table(lights)}
    )
    path = claimed_path(directory)
    tmp = path.with_name(f".{CLAIMED_FILE}.{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def read_claimed(directory: Path) -> tuple[WheelsConfig, LightsConfig] | None:
    """The recorded wheels and lights, or None when there is no record.

    A record that exists but cannot be trusted raises `ConfigError`.
    """
    path = claimed_path(directory)
    if not path.is_file():
        return None
    data = load_toml_file(path, ConfigError)
    return parse_wheels(data, str(path)), parse_lights(data, str(path))
