"""What a session header records about its set-up, so a reviewer can audit and re-run it.

The character is kept as played: its canonical TOML text (``character_to_toml``, which
loads back to the same character) and the SHA-256 of that text, so two sessions of one
file name with different contents never look alike. A scenario keeps its TOML text and
hash, a shape model its file's hash and format, a robot its configuration values, and
the command its arguments and parsed options. ``yolo-robot replay LOG --rerun`` uses them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from yolo_robot.characters.model import Character

__all__ = [
    "character_setup",
    "command_setup",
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
    from yolo_robot.characters.builder import character_to_toml, same_character
    from yolo_robot.characters.loader import load_characters_text

    try:
        text = character_to_toml(character)
        if not same_character(load_characters_text(text), character):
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
