"""Study metadata: pseudonymous codes, the session header, and log file names.

Child data protection starts here: participants are codes (``P07``), never names: a code
that does not match the study's participant-code pattern (default: capital letters then
digits) is refused because it is most likely a name typed by mistake. A study session
records the guardian's consent, the child's assent and age, or does not start. Logs go
to a local folder per participant (so deleting a child's data is one command) under names
made of the code, the date and a random session id, so one never replaces another.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import date
from enum import StrEnum
from pathlib import Path
from typing import Any

from yolo_robot.checks import Problems, join, list_of, load_toml_file, show, text
from yolo_robot.errors import StudyError, StudyFileError

__all__ = [
    "DEFAULT_LOG_DIR",
    "DEFAULT_PARTICIPANT_PATTERN",
    "Assent",
    "StudyError",
    "StudyFileError",
    "StudyInfo",
    "bids_label",
    "check_code",
    "check_participant",
    "field_problems",
    "load_study_file",
    "parse_age",
    "study_log_path",
]

DEFAULT_LOG_DIR = Path("logs")
_CODE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,39}$")


def check_code(kind: str, value: str) -> str:
    """Return ``value`` if it is a safe pseudonymous code, else raise ``StudyError``."""
    if not isinstance(value, str) or not _CODE.fullmatch(value):
        raise StudyError(
            f"{kind} {show(value)}: use a short code of letters, digits, '-', '_' or '.' "
            "(1–40 characters, no spaces)"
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


class Assent(StrEnum):
    """Did the child agree to play while recorded? (Asked in words a child understands.)"""

    YES = "yes"
    NO = "no"
    NOT_ASKED = "not-asked"


#: The default participant code: one to three capital letters, then one to four digits
#: (``P07``, ``KG12``): ``Emma7`` or ``emma`` are refused as likely names.
DEFAULT_PARTICIPANT_PATTERN = r"[A-Z]{1,3}[0-9]{1,4}"
_AGE_YEARS = re.compile(r"^[0-9]{1,3}$")
_AGE_BAND = re.compile(r"^([0-9]{1,3})-([0-9]{1,3})$")
_MAX_AGE = 120


def check_participant(value: str, pattern: str = DEFAULT_PARTICIPANT_PATTERN) -> str:
    """``value`` if it is a safe code matching the study's participant-code ``pattern``."""
    check_code("participant id", value)
    try:
        matches = re.fullmatch(pattern, value) is not None
    except re.error as exc:
        raise StudyError(
            f"participant code pattern {show(pattern)} is not a regex: {exc}"
        ) from None
    if not matches:
        hint = " (one to three capital letters then digits, e.g. P07)"
        raise StudyError(
            f"participant id {show(value)} does not match the study's participant-code "
            f"pattern {show(pattern)}{hint if pattern == DEFAULT_PARTICIPANT_PATTERN else ''}: "
            "it may be a name (names must never reach the log)"
        )
    return value


def check_date(kind: str, value: str) -> str:
    """An ISO calendar date (``2026-05-14``), not in the future."""
    try:
        day = date.fromisoformat(value) if isinstance(value, str) and len(value) == 10 else None
    except ValueError:
        day = None
    if day is None:
        raise StudyError(f"{kind} {show(value)}: use a date YYYY-MM-DD, e.g. 2026-05-14")
    if day > date.today():
        raise StudyError(f"{kind} {show(value)} is in the future")
    return value


def parse_age(value: str | int) -> tuple[int | None, str | None]:
    """(age in years, age band) of ``7`` or ``"6-8"``; a band's lower end below its upper."""
    raw = str(value).strip() if isinstance(value, int | str) and not isinstance(value, bool) else ""
    if _AGE_YEARS.fullmatch(raw) and int(raw) <= _MAX_AGE:
        return int(raw), None
    band = _AGE_BAND.fullmatch(raw)
    if band and int(band[1]) < int(band[2]) <= _MAX_AGE:
        return None, raw
    raise StudyError(
        f"age {show(value)}: give whole years (7) or a band of years (6-8), at most {_MAX_AGE}"
    )


@dataclass(frozen=True)
class StudyInfo:
    """What the experimenter gives for one session; all optional outside study mode.

    The study's own fields (name, authors, licence, ethics approval, funding, the
    participant-code pattern) usually come from a study file (`load_study_file`);
    the child's (code, consent, assent, age) from the file's participant table or the
    command line. Study mode refuses to start without the guardian's consent recorded.
    """

    participant_id: str | None = None
    condition: str | None = None
    experimenter: str | None = None
    study_mode: bool = False
    sync: bool | None = None  # None: on in study mode, off otherwise
    #: The day a parent or guardian gave informed consent (YYYY-MM-DD): consent is "yes".
    consent_date: str | None = None
    assent: str | None = None
    #: Whole years (``"7"``) or a band (``"6-8"``).
    age: str | None = None
    study_name: str | None = None
    authors: tuple[str, ...] = ()
    license: str | None = None
    ethics_approval: str | None = None
    funding: str | None = None
    participant_pattern: str = DEFAULT_PARTICIPANT_PATTERN

    def __post_init__(self) -> None:
        given = {attr: getattr(self, attr) for attr in _FIELD_CHECKS}
        problems = field_problems(given, self.participant_pattern)
        if problems:
            raise StudyError("; ".join(problems))
        if self.study_mode and self.participant_id is None:
            raise StudyError("study mode needs a participant id (e.g. --participant P07)")
        if self.study_mode and self.consent_date is None:
            raise StudyError(
                f"study mode needs the guardian's consent recorded for {self.participant_id}: "
                "--consent-date YYYY-MM-DD (the day it was given), or consent_date in the "
                "study file's [participants."
                f"{self.participant_id}] table"
            )
        if self.study_mode and self.assent == Assent.NO:
            raise StudyError(
                f"{self.participant_id} did not assent (assent = no): no study session "
                "without the child's agreement"
            )

    @property
    def sync_on(self) -> bool:
        return self.study_mode if self.sync is None else self.sync

    def header(self) -> dict[str, Any]:
        """Fields for the ``session_start`` event (always present, null when not given)."""
        years, band = parse_age(self.age) if self.age is not None else (None, None)
        return {
            "participant_id": self.participant_id,
            "condition": self.condition,
            "experimenter": self.experimenter,
            "study_mode": self.study_mode,
            "sync": self.sync_on,
            "guardian_consent": "yes" if self.consent_date else None,
            "consent_date": self.consent_date,
            "assent": self.assent,
            "age_years": years,
            "age_band": band,
            "study": {
                "name": self.study_name,
                "authors": list(self.authors),
                "license": self.license,
                "ethics_approval": self.ethics_approval,
                "funding": self.funding,
                "participant_pattern": self.participant_pattern,
            },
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


def _check_assent(value: str, _: str) -> None:
    if value not in tuple(Assent):
        raise StudyError(f"assent {show(value)}: use one of {', '.join(a.value for a in Assent)}")


def _check_participant(value: str, pattern: str) -> None:
    check_participant(value, pattern)
    bids_label("participant id", value)


#: Each field's check (StudyError if it is wrong), given the value and the participant-code
#: pattern; run one by one so that every wrong field is said at once.
_FIELD_CHECKS: dict[str, Callable[[str, str], Any]] = {
    "participant_id": _check_participant,
    "condition": lambda v, _: check_code("condition", v),
    "experimenter": lambda v, _: check_code("experimenter code", v),
    "consent_date": lambda v, _: check_date("consent date", v),
    "assent": _check_assent,
    "age": lambda v, _: parse_age(v),
}


def field_problems(values: dict[str, Any], pattern: str = DEFAULT_PARTICIPANT_PATTERN) -> list[str]:
    """What is wrong with each given StudyInfo field in ``values`` (all, not the first)."""
    out = []
    for attr, check in _FIELD_CHECKS.items():
        if values.get(attr) is None:
            continue
        try:
            check(values[attr], pattern)
        except StudyError as exc:
            out.append(str(exc))
    return out


#: The keys of a study file's ``[study]`` table → StudyInfo fields (declared once: the
#: reader, its messages and docs/study.md's table use it).
STUDY_KEYS: dict[str, str] = {
    "name": "study_name",
    "authors": "authors",
    "license": "license",
    "ethics_approval": "ethics_approval",
    "funding": "funding",
    "participant_pattern": "participant_pattern",
    "experimenter": "experimenter",
    "condition": "condition",
}
#: The keys of a study file's ``[participants.<code>]`` tables → StudyInfo fields.
PARTICIPANT_KEYS: dict[str, str] = {
    "consent_date": "consent_date",
    "assent": "assent",
    "age": "age",
    "condition": "condition",
}
_LINE = text(500, strip=True, non_empty=True)


def _as_text(v: Any) -> str:
    if isinstance(v, date):
        return v.isoformat()  # a TOML date: consent_date = 2026-05-14
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)  # age = 7
    return _LINE(v)


def load_study_file(path: str | Path, participant: str | None = None) -> dict[str, Any]:
    """The StudyInfo fields a study file gives (for ``participant``: its table too).

    Every problem is reported at once with its key (``StudyFileError``); a participant
    with no table is fine here (study mode then asks for the consent date).
    """
    name = str(path)
    data = load_toml_file(path, StudyFileError, name)
    pr = Problems()
    pr.check_keys(data, ("study", "participants"), "")
    fields: dict[str, Any] = {}
    study = pr.table(data.get("study", {}), "study")
    pr.check_keys(study, STUDY_KEYS, "study")
    for key, attr in STUDY_KEYS.items():
        if key == "authors":
            none: list[str] = []
            authors = pr.get(study, key, "study", list_of(_LINE, min_length=1), none)
            if authors:
                fields[attr] = tuple(authors)
        elif key in study:
            value = pr.get(study, key, "study", _as_text, None)
            if value is not None:
                fields[attr] = value
    try:
        re.compile(str(fields.get("participant_pattern", DEFAULT_PARTICIPANT_PATTERN)))
    except re.error as exc:
        pr.add("study.participant_pattern", f"not a regular expression: {exc}")
        fields.pop("participant_pattern")
    people = pr.table(data.get("participants", {}), "participants")
    for code, table in people.items():
        where = join("participants", code)
        row = pr.table(table, where)
        pr.check_keys(row, PARTICIPANT_KEYS, where)
        values: dict[str, Any] = {
            attr: pr.get(row, k, where, _as_text, None)
            for k, attr in PARTICIPANT_KEYS.items()
            if k in row
        }
        values = {k: v for k, v in values.items() if v is not None}
        pattern = fields.get("participant_pattern", DEFAULT_PARTICIPANT_PATTERN)
        for problem in field_problems({**values, "participant_id": code}, pattern):
            pr.add(where, problem)
        if code == participant:
            fields.update(values)
    pr.raise_for(StudyFileError, name)
    return fields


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
