"""Find and delete a participant's session logs (a child's right to have data erased).

A log belongs to a participant when its header says so, wherever it lies under the log
folder (not only in ``logs/<id>/``: a log given ``--log`` elsewhere in it counts too).
Exports made beside a log (same stem) go with it; the emptied participant folder too.

Exports often live elsewhere (an ELAN file beside the video, a report folder), so more
folders can be searched (``also``): there, files named after a doomed log, BIDS files of
the participant and ELAN files whose ``yolo:session_id`` is one of the participant's
sessions are deleted too. A file that only *mentions* the participant or a session (a
report or a table of several children) is never deleted, because it holds other
children's data as well: it is reported (``leftovers``) for a person to edit or regenerate.
"""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from yolo_robot.events import EventType
from yolo_robot.research.study import is_bids_label

__all__ = [
    "Deletion",
    "delete_participant",
    "find_sessions_by_participant",
    "leftovers",
    "participant_files",
    "record_export",
    "recorded_exports",
    "session_ids",
]

#: Files searched for mentions of a participant (text formats the exports write).
_TEXT_SUFFIXES = {".csv", ".tsv", ".json", ".html", ".eaf", ".boris", ".txt", ".jsonl"}
_MAX_SCAN_BYTES = 50 * 1024 * 1024
#: Beside each log, the exports made from it (one JSON line each): ``<stem>.exports.jsonl``
#: would be read as a log, hence a name of its own.
MANIFEST_SUFFIX = ".exports"
#: Kinds of export that hold several sessions: never deleted, only reported.
SHARED_KINDS = frozenset({"report", "csv-combined", "bids-dataset"})


def _header(log: Path) -> dict[str, object] | None:
    try:
        with log.open(encoding="utf-8", errors="replace") as f:
            first = f.readline()
        head = json.loads(first)
    except (OSError, ValueError):
        return None
    if not isinstance(head, dict) or head.get("type") != EventType.SESSION_START:
        return None
    return head


def _participant_of(log: Path) -> str | None:
    head = _header(log)
    if head is None:
        return None
    pid = head.get("participant_id")
    return str(pid) if pid else ""


def find_sessions_by_participant(folder: Path) -> dict[str, list[Path]]:
    """participant id ("" for none) → the session logs under ``folder``."""
    found: dict[str, list[Path]] = {}
    for log in sorted(folder.rglob("*.jsonl")):
        pid = _participant_of(log)
        if pid is not None:
            found.setdefault(pid, []).append(log)
    return found


def _logs_of(folders: Iterable[Path], participant: str) -> list[Path]:
    if not participant:
        return []
    logs: set[Path] = set()
    for folder in folders:
        if folder.is_dir():
            logs.update(find_sessions_by_participant(folder).get(participant, []))
    return sorted(logs)


def session_ids(logs: Iterable[Path]) -> list[str]:
    """The session ids in the headers of ``logs`` (what exports made elsewhere carry)."""
    out = []
    for log in logs:
        head = _header(log)
        if head is not None and head.get("session_id"):
            out.append(str(head["session_id"]))
    return out


def _eaf_session(path: Path) -> str | None:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return None
    for prop in root.iter("PROPERTY"):
        if prop.get("NAME") == "yolo:session_id":
            return prop.text
    return None


def _bids_prefix(participant: str) -> str | None:
    """``sub-<code>_`` when the code is a BIDS label (only those are exported as BIDS); the
    code itself, never a cleaned-up version of it, so ``P-07`` never matches ``P07``."""
    return f"sub-{participant}_" if is_bids_label(participant) else None


def participant_files(folder: Path, participant: str, also: Sequence[Path] = ()) -> list[Path]:
    """Every file to delete for ``participant``: logs and the exports of those logs, beside
    them and (same names, BIDS names, ELAN files of the sessions) in the ``also`` folders.

    Each file once, as an absolute path (a relative ``--logs`` and the absolute paths the
    export records hold name the same files).
    """
    logs = [p.resolve() for p in _logs_of([folder, *also], participant)]
    files: set[Path] = set(logs)
    bids = _bids_prefix(participant)
    stems = {log.stem for log in logs}
    for log in logs:
        files.update(p.resolve() for p in log.parent.glob(f"{log.stem}.*") if p.is_file())
        if bids is not None:
            files.update(p.resolve() for p in log.parent.glob(f"{bids}*") if p.is_file())
    files.update(
        p.resolve()
        for kind, p in recorded_exports(logs)
        if kind not in SHARED_KINDS and p.is_file()
    )
    ids = set(session_ids(logs))
    for extra in also:
        if not extra.is_dir():
            continue
        for p in extra.rglob("*"):
            if not p.is_file():
                continue
            named = p.name.split(".")[0] in stems or (bids is not None and p.name.startswith(bids))
            if named or (p.suffix == ".eaf" and _eaf_session(p) in ids):
                files.add(p.resolve())
    return sorted(files)


def leftovers(
    folders: Sequence[Path], participant: str, ids: Iterable[str], skip: Iterable[Path] = ()
) -> list[Path]:
    """Files in ``folders`` (but not ``skip``) that mention the participant or one of the
    session ``ids``: reports, tables of several children. Left for a person to edit."""
    words = [w for w in (participant, *ids) if w]
    if not words:
        return []
    alternatives = "|".join(map(re.escape, words))
    pattern = re.compile(rf"(?<![A-Za-z0-9])({alternatives})(?![A-Za-z0-9])")
    gone = {p.resolve() for p in skip}
    found: set[Path] = set()
    for folder in folders:
        if not folder.is_dir():
            continue
        for p in folder.rglob("*"):
            if p.suffix.lower() not in _TEXT_SUFFIXES or p.resolve() in gone or not p.is_file():
                continue
            try:
                if p.stat().st_size > _MAX_SCAN_BYTES:
                    continue
                text = p.read_text(encoding="utf-8", errors="replace")
            except OSError:
                continue
            if pattern.search(text):
                found.add(p)
    return sorted(found)


def recorded_exports(logs: Iterable[Path]) -> list[tuple[str, Path]]:
    """(kind, path) of every export recorded beside ``logs`` (see ``record_export``)."""
    out = []
    for log in logs:
        manifest = log.with_name(log.stem + MANIFEST_SUFFIX)
        try:
            lines = manifest.read_text(encoding="utf-8").splitlines()
        except OSError:
            continue
        for line in lines:
            try:
                entry = json.loads(line)
                out.append((str(entry["kind"]), Path(entry["path"])))
            except (ValueError, KeyError, TypeError):
                continue  # a cut-off last line
    return out


def record_export(log: Path, kind: str, path: Path) -> None:
    """Note beside ``log`` that ``path`` was made from it, so deleting the participant can
    find it wherever it went (or say it cannot). Best effort: a read-only folder is fine."""
    entry = json.dumps({"kind": kind, "path": str(path.resolve())})
    try:
        with log.with_name(log.stem + MANIFEST_SUFFIX).open("a", encoding="utf-8") as f:
            f.write(entry + "\n")
    except OSError:
        pass


@dataclass(frozen=True)
class Deletion:
    """What ``delete_participant`` did: files deleted, files it could not delete (why), and
    logs of the participant still found afterwards (all three listed to the user)."""

    deleted: list[Path] = field(default_factory=list)
    failed: list[tuple[Path, str]] = field(default_factory=list)
    remaining: list[Path] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return not self.failed and not self.remaining


def delete_participant(folder: Path, participant: str, also: Sequence[Path] = ()) -> Deletion:
    """Delete the participant's files (see ``participant_files``).

    Idempotent (a file gone already is not an error, a second run deletes nothing and
    succeeds), and checked: any file that could not be deleted, and any log of the
    participant found again afterwards, is in the result rather than silently left.
    """
    files = participant_files(folder, participant, also)
    deleted: list[Path] = []
    failed: list[tuple[Path, str]] = []
    for f in files:
        try:
            f.unlink()
        except FileNotFoundError:
            continue  # gone already (another run, another process): what we wanted
        except OSError as exc:
            failed.append((f, exc.strerror or str(exc)))
            continue
        deleted.append(f)
    for f in deleted:  # a BIDS dataset's sub-<p>/ses-<id>/beh folders, once emptied
        d = f.parent
        while d.name.startswith(("sub-", "ses-", "beh")) and d.is_dir() and not any(d.iterdir()):
            d.rmdir()
            d = d.parent
    own = folder / participant
    if participant and own.is_dir() and not any(own.iterdir()):
        own.rmdir()
    failed_paths = {f for f, _ in failed}
    remaining = [
        p.resolve()
        for p in _logs_of([folder, *also], participant)
        if p.resolve() not in failed_paths
    ]
    return Deletion(deleted, failed, remaining)
