"""Study metadata: pseudonymous codes, the session header, and log file names.

Child data protection starts here: participants are codes (``P07``), never names, and a
code without a digit is refused because it is most likely a name typed by mistake. Logs go
to a local folder per participant (so deleting a child's data is one command) under names
made of the code, the date and a random session id, so one never replaces another.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yolo_robot.checks import show
from yolo_robot.errors import StudyError

__all__ = [
    "DEFAULT_LOG_DIR",
    "StudyError",
    "StudyInfo",
    "bids_label",
    "check_code",
    "study_log_path",
]

DEFAULT_LOG_DIR = Path("logs")
_CODE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,39}$")


def check_code(kind: str, value: str, *, need_digit: bool = False) -> str:
    """Return ``value`` if it is a safe pseudonymous code, else raise ``StudyError``."""
    if not _CODE.fullmatch(value):
        raise StudyError(
            f"{kind} {show(value)}: use a short code of letters, digits, '-', '_' or '.' "
            "(1–40 characters, no spaces)"
        )
    if need_digit and not any(c.isdigit() for c in value):
        raise StudyError(
            f"{kind} {show(value)} has no digit and may be a name; use a pseudonymous code "
            "such as P07 (names must never reach the log)"
        )
    return value


_BIDS_LABEL = re.compile(r"^[A-Za-z0-9]{1,40}$")


def bids_label(kind: str, value: str) -> str:
    """``value`` as a BIDS label (``sub-<label>``): it must already be one — letters and
    digits only — else ``StudyError``.

    The one rule for BIDS labels (StudyInfo, the BIDS export and participant deletion use
    it). Refusing, rather than dropping the other characters, keeps one code one label:
    dropping them made ``P-07``, ``P_07`` and ``P07`` all ``sub-P07``, so deleting one child
    deleted another's files.
    """
    if not isinstance(value, str) or not _BIDS_LABEL.fullmatch(value):
        shown = show(value)
        suggestion = re.sub(r"[^A-Za-z0-9]", "", value) if isinstance(value, str) else ""
        hint = f" (e.g. {suggestion!r}, if no other participant has it)" if suggestion else ""
        raise StudyError(f"{kind} {shown} is not a BIDS label: use letters and digits only{hint}")
    return value


def is_bids_label(value: str) -> bool:
    return isinstance(value, str) and bool(_BIDS_LABEL.fullmatch(value))


@dataclass(frozen=True)
class StudyInfo:
    """What the experimenter gives for one session; all optional outside study mode."""

    participant_id: str | None = None
    condition: str | None = None
    experimenter: str | None = None
    study_mode: bool = False
    sync: bool | None = None  # None: on in study mode, off otherwise

    def __post_init__(self) -> None:
        if self.participant_id is not None:
            check_code("participant id", self.participant_id, need_digit=True)
            bids_label("participant id", self.participant_id)
        if self.condition is not None:
            check_code("condition", self.condition)
        if self.experimenter is not None:
            check_code("experimenter code", self.experimenter)
        if self.study_mode and self.participant_id is None:
            raise StudyError("study mode needs a participant id (e.g. --participant P07)")

    @property
    def sync_on(self) -> bool:
        return self.study_mode if self.sync is None else self.sync

    def header(self) -> dict[str, Any]:
        """Fields for the ``session_start`` event (always present, null when not given)."""
        return {
            "participant_id": self.participant_id,
            "condition": self.condition,
            "experimenter": self.experimenter,
            "study_mode": self.study_mode,
            "sync": self.sync_on,
        }

    def header_for(self, character_source: str) -> dict[str, Any]:
        """The header, with a character file named by its file name only in study mode
        (a path can hold a user name: /home/<name>/...)."""
        header = self.header()
        if self.study_mode and character_source.endswith(".toml"):
            header["character_source"] = Path(character_source).name
        return header

    def log_path(self, session_id: str, folder: Path | None = None) -> Path | None:
        """Where a study session's log goes (None: not a study session, the caller decides)."""
        if not (self.study_mode or self.participant_id is not None):
            return None
        return study_log_path(self.participant_id, session_id, folder=folder or DEFAULT_LOG_DIR)


def study_log_path(
    participant_id: str | None,
    session_id: str,
    *,
    folder: Path = DEFAULT_LOG_DIR,
    when: float | None = None,
) -> Path:
    """``logs/P07/P07_20260514-101500_<session id>.jsonl``: unique and sortable by date."""
    stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(when))
    who = participant_id or "anonymous"
    return folder / who / f"{who}_{stamp}_{session_id}.jsonl"
