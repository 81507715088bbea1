"""What a session header records about its set-up, so a reviewer can audit and re-run it.

The character is kept as played: its canonical TOML text (``character_to_toml``, which
loads back to the same character) and the SHA-256 of that text, so two sessions of one
file name with different contents never look alike. A scenario keeps its TOML text and
hash, a shape model its file's hash and format, a robot its configuration values, and
the command its arguments and parsed options. ``yolo-robot replay LOG --rerun`` uses them.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import os
import platform
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from yolo_robot.characters.model import Character

__all__ = [
    "TRACKED_LIBRARIES",
    "character_setup",
    "command_setup",
    "git_setup",
    "library_versions",
    "os_setup",
    "recognizer_setup",
    "robot_config_setup",
    "scenario_setup",
    "text_sha256",
]


def text_sha256(text: str) -> str:
    """SHA-256 of UTF-8 text, hex: what the header stores next to each text it keeps."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def character_setup(character: Character) -> dict[str, Any]:
    """``character_toml`` and ``character_sha256`` (null with a reason when a character
    built in Python holds behaviours that TOML cannot say)."""
    from yolo_robot.characters.loader import load_character_text
    from yolo_robot.characters.serialize import character_to_toml, same_character

    try:
        text = character_to_toml(character)
        if not same_character(load_character_text(text), character):
            raise ValueError("its TOML form plays differently")
    except Exception as exc:  # noqa: BLE001 - any custom behaviour: say why, keep running
        return {
            "character_toml": None,
            "character_sha256": None,
            "character_toml_error": f"{type(exc).__name__}: {exc}",
        }
    return {"character_toml": text, "character_sha256": text_sha256(text)}


def recognizer_setup(recognizer: object | None) -> dict[str, Any] | None:
    """The shape recogniser: its class, and for a model file its name, hash and format."""
    if recognizer is None:
        return None
    cls = type(recognizer)
    out: dict[str, Any] = {"class": f"{cls.__module__}.{cls.__qualname__}"}
    describe = getattr(recognizer, "describe", None)
    if callable(describe):
        try:
            info = describe()
        except Exception as exc:  # noqa: BLE001 - a plug-in recogniser: record, don't stop
            info = {"describe_error": f"{type(exc).__name__}: {exc}"}
        if isinstance(info, Mapping):
            out.update(info)
    return out


def scenario_setup(scenario: Any) -> dict[str, Any]:
    """The simulated child's script: name, file name, TOML text and its hash."""
    text = str(getattr(scenario, "text", "") or "")
    return {
        "scenario": str(getattr(scenario, "name", "")),
        "scenario_source": Path(str(getattr(scenario, "source", "") or "")).name or None,
        "scenario_toml": text or None,
        "scenario_sha256": text_sha256(text) if text else None,
    }


def robot_config_setup(config: Any) -> dict[str, Any]:
    """The robot's configuration values (pins, LEDs, sensor) beside where they came from."""
    is_instance = dataclasses.is_dataclass(config) and not isinstance(config, type)
    values = dataclasses.asdict(config) if is_instance else {}
    values.pop("source", None)
    return {"robot_config": str(getattr(config, "source", "")), "robot_config_values": values}


def _jsonable(value: Any) -> Any:
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return None


def _redact(arg: str, study_mode: bool) -> str:
    """In study mode a path keeps only its file name (a folder can hold a person's name)."""
    if study_mode and (os.sep in arg or "/" in arg):
        if arg.startswith("-") and "=" in arg:
            opt, _, value = arg.partition("=")
            return f"{opt}={Path(value).name}"
        return Path(arg).name
    return arg


def command_setup(
    argv: Sequence[str] | None, options: Mapping[str, Any], *, study_mode: bool = False
) -> dict[str, Any]:
    """``command`` (the arguments as typed) and ``options`` (every parsed option, defaults
    included, so a later version's new defaults cannot hide what this run used)."""
    opts: dict[str, Any] = {}
    for key, value in sorted(options.items()):
        if key in ("func", "argv") or key.startswith("_"):
            continue
        v = _jsonable(value)
        if v is None and value is not None:
            continue  # not plain data (an injected object): not an option a person gave
        opts[key] = _redact(v, study_mode) if isinstance(v, str) else v
    command = None if argv is None else ["yolo-robot", *(_redact(a, study_mode) for a in argv)]
    return {"command": command, "options": opts}


#: Libraries whose versions the header records when they ran (import name → distribution).
TRACKED_LIBRARIES: dict[str, str] = {
    "numpy": "numpy",
    "sklearn": "scikit-learn",
    "gpiozero": "gpiozero",
    "lgpio": "lgpio",
    "evdev": "evdev",
    "neopixel": "adafruit-circuitpython-neopixel",
    "board": "Adafruit-Blinka",
    "adafruit_raspberry_pi5_neopixel_write": "Adafruit-Blinka-Raspberry-Pi5-Neopixel",
    "_rpi_ws281x": "rpi_ws281x",
    "starlette": "starlette",
    "uvicorn": "uvicorn",
    "paho": "paho-mqtt",
}


def library_versions(modules: Mapping[str, object] | None = None) -> dict[str, str]:
    """yolo-robot, Python and every tracked library loaded in this process (the ones that
    ran), with its installed version."""
    from importlib import metadata

    from yolo_robot import __version__

    loaded = sys.modules if modules is None else modules
    out = {"yolo_robot": __version__, "python": platform.python_version()}
    for module, dist in TRACKED_LIBRARIES.items():
        if module in loaded:
            try:
                out[dist] = metadata.version(dist)
            except metadata.PackageNotFoundError:
                out[dist] = "unknown"
    return out


def os_setup() -> dict[str, str]:
    """The operating system and machine the session ran on (no host or user name)."""
    return {
        "system": platform.system(),
        "release": platform.release(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "implementation": platform.python_implementation(),
    }


#: What `git_setup` asks git: the commit and the changed tracked files in one answer.
_GIT_STATUS = ("status", "--porcelain=v2", "--branch", "--untracked-files=no")


@functools.cache
def git_setup(where: Path | None = None) -> dict[str, Any] | None:
    """The commit of the checkout yolo-robot runs from, and whether tracked files differ
    from it (looked up once per process); None when it is not run from a git checkout
    (an installed package) or git is absent."""
    here = (where or Path(__file__)).resolve()
    root = next((d for d in here.parents if (d / ".git").exists()), None)
    if root is None or not (root / "pyproject.toml").exists():
        return None
    try:
        # One git process for both (a session's start is part of a story's CPU): the
        # ``# branch.oid`` header line is the commit, any other line a changed file.
        status = subprocess.run(
            ["git", "-C", str(root), *_GIT_STATUS],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    lines = status.splitlines()
    commit = next((ln.split()[2] for ln in lines if ln.startswith("# branch.oid ")), None)
    if commit is None or commit == "(initial)":  # no commit yet
        return None
    return {"commit": commit, "modified": any(not ln.startswith("#") for ln in lines)}
