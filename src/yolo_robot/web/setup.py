"""What the page may change about the next sessions: the character and the study codes.

Each change is checked whole before anything is applied (an upload with one problem
changes nothing), then starts a new session, so its header and log name are right from
the first event.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from yolo_robot.behaviors import Behavior
from yolo_robot.characters import Character, find_character, list_characters
from yolo_robot.characters.loader import load_character_text
from yolo_robot.checks import Invalid, page_text
from yolo_robot.errors import CharacterError, PanelError
from yolo_robot.web.panel import MAX_UPLOAD_BYTES, StudyCodes
from yolo_robot.web.runner import SessionRunner

__all__ = ["PanelSetup"]


def _safe_label(name: str) -> str:
    """A file name from the page reduced to something harmless to display."""
    cleaned = re.sub(r"[^A-Za-z0-9._ -]", "", name)[:80].strip()
    return cleaned or "upload.toml"


class PanelSetup:
    """Changes ``runner``'s spec for the next sessions and starts one."""

    def __init__(
        self,
        runner: SessionRunner,
        catalogue_of: Callable[[Character], Mapping[str, Behavior]],
    ) -> None:
        self.runner = runner
        self._catalogue_of = catalogue_of
        #: The character's behaviours the page may play, by id (``behavior_catalogue``).
        self.catalogue = catalogue_of(runner.spec.character)

    def choose_character(self, name: str) -> None:
        """Switch to a shipped character by name (never a path) and start afresh."""
        if name not in list_characters():
            raise PanelError(f"no character named {name!r}")
        self._apply(character=find_character(name))

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character:
        """Validate an uploaded character; apply it only when it has no problem at all."""
        if len(text.encode("utf-8")) > MAX_UPLOAD_BYTES:
            raise PanelError(f"the file is larger than {MAX_UPLOAD_BYTES // 1024} KiB")
        label = _safe_label(filename)
        try:
            character = load_character_text(page_text(text), label)
        except Invalid as exc:
            raise PanelError(f"{label}: {exc}") from None
        except CharacterError as exc:
            raise PanelError(str(exc)) from None
        self._apply(character=character)
        return character

    def set_study(self, codes: StudyCodes) -> None:
        """Set the child's codes and consent ("" for none) and start a new session with
        them, so that its header and log name are right from the first event. They are
        checked as on the command line: a participant code not matching the study's pattern
        is refused (it may be a name), study mode needs the consent date; the study's own
        metadata, experimenter, study mode and sync stay as the command gave them.
        """
        from yolo_robot.research.study import StudyError, StudyInfo

        try:
            study = replace(
                self.runner.spec.study or StudyInfo(),
                participant_id=codes.participant or None,
                condition=codes.condition or None,
                consent_date=codes.consent_date or None,
                assent=codes.assent or None,
                age=codes.age or None,
            )
        except StudyError as exc:
            raise PanelError(str(exc)) from None
        self._apply(study=study)

    def _apply(self, **changes: Any) -> None:
        if "character" in changes:
            self.catalogue = self._catalogue_of(changes["character"])
        self.runner.reconfigure(**changes)
        self.runner.start()
