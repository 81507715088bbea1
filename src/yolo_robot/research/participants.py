"""Find and delete a participant's session logs (a child's right to have data erased).

A log belongs to a participant when its header says so, wherever it lies under the log
folder (not only in ``logs/<id>/``: a log given ``--log`` elsewhere in it counts too).
Exports made beside a log (same stem) go with it; the emptied participant folder too.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["delete_participant", "find_sessions_by_participant", "participant_files"]


def _participant_of(log: Path) -> str | None:
    try:
        with log.open(encoding="utf-8", errors="replace") as f:
            first = f.readline()
        head = json.loads(first)
    except (OSError, ValueError):
        return None
    if not isinstance(head, dict) or head.get("type") != "session_start":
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


def participant_files(folder: Path, participant: str) -> list[Path]:
    """Every file to delete for ``participant``: logs and the exports beside them."""
    logs = find_sessions_by_participant(folder).get(participant, []) if participant else []
    files: set[Path] = set(logs)
    bids = "sub-" + "".join(c for c in participant if c.isalnum()) + "_"
    for log in logs:
        files.update(p for p in log.parent.glob(f"{log.stem}.*") if p.is_file())
        files.update(p for p in log.parent.glob(f"{bids}*") if p.is_file())
    return sorted(files)


def delete_participant(folder: Path, participant: str) -> list[Path]:
    """Delete the participant's files (see ``participant_files``); returns what went."""
    files = participant_files(folder, participant)
    for f in files:
        f.unlink()
    own = folder / participant
    if own.is_dir() and not any(own.iterdir()):
        own.rmdir()
    return files
