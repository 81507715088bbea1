"""Errors of yolo-robot.

Every error the package raises derives from `YoloError`, so callers can catch the
project's failures in one place; each leaf also derives from the builtin that describes it
best (gpiozero's pattern), so generic ``except ValueError`` code keeps working. They are
all declared here, the errors of the apps and the research tools too, so the whole family
can be read in one place; the modules that raise them re-export them under their old
names (``yolo_robot.shapes.model.ModelError`` is this module's ``ModelError``).
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "BehaviorError",
    "CharacterError",
    "ConfigError",
    "ExportError",
    "HardwareError",
    "HubError",
    "HubNotConnected",
    "InputFileError",
    "Invalid",
    "LogError",
    "LogWriteError",
    "MissingExtraError",
    "ModelError",
    "PanelError",
    "ProtocolError",
    "RerunError",
    "ScenarioError",
    "ServiceError",
    "StudyError",
    "StudyFileError",
    "TraceError",
    "YoloError",
]


class YoloError(Exception):
    """Root of every error raised by yolo-robot."""


class InputFileError(YoloError, ValueError):
    """A file given by a user is wrong; carries every problem found, each with its place.

    All problems are collected before raising, so the user fixes the file in one pass, and
    nothing is applied from a file that has any problem.

    Args:
        source: the file (or label) the problems are in.
        problems: every problem found, each ``place: what is wrong``.
    """

    def __init__(self, source: str, problems: Sequence[str]) -> None:
        self.source = source
        self.problems = list(problems)
        lines = [f"{source}: {p}" for p in self.problems]
        super().__init__("\n".join(lines) if lines else source)


class CharacterError(InputFileError):
    """A character file (or character object) is invalid."""


class ScenarioError(InputFileError):
    """A scenario file is invalid."""


class TraceError(InputFileError):
    """A movement-trace file is invalid."""


class ConfigError(InputFileError):
    """A robot configuration file is invalid."""


class LogError(InputFileError):
    """A session log cannot be read: not a log, or a damaged line (named by its number)."""


class LogWriteError(YoloError, OSError):
    """The session log cannot be written (disk full, folder gone): the session stops safely
    and this one error says which file and what failed."""


class BehaviorError(YoloError, ValueError):
    """A behaviour was built with parameters outside what it accepts."""


class HardwareError(YoloError, OSError):
    """The robot's hardware is missing or failed."""


class ModelError(YoloError, ValueError):
    """A shape model file is missing, unreadable or not a model of this version."""


class ExportError(YoloError, ValueError):
    """An export cannot be written as asked (e.g. it would replace an existing file)."""


class StudyError(YoloError, ValueError):
    """A study option is not acceptable (e.g. a participant id that looks like a name)."""


class MissingExtraError(YoloError, ImportError):
    """A command needs an optional part of the package that is not installed; the message
    says which extra installs it (``pip install 'yolo-robot[research]'``)."""


class StudyFileError(InputFileError):
    """A study file (its metadata, authors, participants' consent) is invalid."""


class PanelError(YoloError, ValueError):
    """A request from the page that cannot be done; its message goes back to the page."""


class ProtocolError(YoloError, ValueError):
    """A message that is not one the page may send (``request``: its type, when known).

    Args:
        message: what is wrong, as the page shows it.
        request: the message's type, when known (the reply names it).
    """

    def __init__(self, message: str, request: str | None = None) -> None:
        super().__init__(message)
        self.request = request


class ServiceError(YoloError, OSError):
    """The service could not be installed or removed."""


class Invalid(YoloError, ValueError):
    """A value (or text) that is not what a reader accepts; ``at`` adds to the key path.

    The typed parsers of `yolo_robot.checks` raise it; the readers turn it into a problem
    of their own error (a `CharacterError` naming the file and the key). ``items`` holds
    (sub-path, message) pairs, so one list parser can report each bad element at its own
    place.

    Args:
        message: what is wrong.
        at: where, as a key path (``"general.hello.blink"``); empty at the top.
        items: several (where, what) pairs instead of one message.
    """

    def __init__(self, message: str = "", at: str = "", *, items: Sequence[tuple[str, str]] = ()):
        self.items = list(items) if items else [(at, message)]
        super().__init__("; ".join(f"{a}: {m}" if a else m for a, m in self.items))


class RerunError(YoloError, ValueError):
    """The log does not hold what a re-run needs (it says what is missing)."""


class HubError(YoloError, ValueError):
    """A hub or robot-login problem that the person can fix (the message says how)."""


class HubNotConnected(HubError):
    """The hub has no connection to its broker right now: a command was not sent."""
