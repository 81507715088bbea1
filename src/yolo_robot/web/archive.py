"""The sessions of this run, listed and served for download until the panel closes.

Each session's own log keeps its entry up to date (a log listener), so listing them costs
no scan of the files; a past session whose log is in a file is served from there, so its
records need not stay in memory.
"""

from __future__ import annotations

import json
import threading
from collections import deque
from dataclasses import dataclass
from typing import Any

from yolo_robot.errors import PanelError
from yolo_robot.events import EventType
from yolo_robot.session import Session

__all__ = ["MAX_LISTED_SESSIONS", "MAX_SESSIONS_IN_MEMORY", "SessionArchive", "jsonl"]

#: Sessions of this run the panel lists for download (the oldest drop off the list; their
#: files stay where they were written).
MAX_LISTED_SESSIONS = 500
#: Sessions without a log file (no log folder) whose records stay in memory to be served;
#: older ones drop off the list (a panel that must keep every log is given a folder).
MAX_SESSIONS_IN_MEMORY = 20


def jsonl(records: list[dict[str, Any]]) -> str:
    """Records as the log file has them: one compact JSON object a line."""
    return "".join(json.dumps(r, ensure_ascii=False, separators=(",", ":")) + "\n" for r in records)


@dataclass
class Kept:
    """One session of this run as the panel lists it, kept up to date by its own log."""

    character: str
    session: Session | None = None
    started: str | None = None
    ended: str | None = None
    events: int = 0

    def see(self, record: dict[str, Any]) -> None:
        """The session's log listener."""
        self.events += 1
        if record.get("type") == EventType.SESSION_START:
            self.started = record.get("wall")
        elif record.get("type") == EventType.SESSION_END:
            self.ended = record.get("wall")


class SessionArchive:
    """Every session started by one panel, oldest first."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._sessions: deque[Kept] = deque(maxlen=MAX_LISTED_SESSIONS)

    def keep(self, kept: Kept) -> None:
        """List a new session; past ones whose logs are in files let go of their records."""
        with self._lock:
            in_memory = []
            for past in self._sessions:
                log = past.session.log if past.session is not None else None
                if log is not None and log.path is not None and past.ended is not None:
                    log.records = []
                elif log is not None and log.path is None:
                    in_memory.append(past)
            for old in in_memory[: max(0, len(in_memory) + 1 - MAX_SESSIONS_IN_MEMORY)]:
                self._sessions.remove(old)
            self._sessions.append(kept)

    def sessions(self) -> list[dict[str, Any]]:
        """The sessions of this run, oldest first: what ``GET /api/sessions`` lists."""
        with self._lock:
            kept = [(k, k.session) for k in self._sessions]
        return [
            {
                "id": session.session_id,
                "character": k.character,
                "started": k.started,
                "ended": k.ended,
                "events": k.events,
                "download": f"/api/sessions/{session.session_id}/log",
            }
            for k, session in kept
            if session is not None
        ]

    def session_log(self, session_id: str) -> tuple[str, bytes]:
        """(character name, the whole JSONL log) of one session of this run, from its file
        when it has one; `PanelError` for an id that is not one of them."""
        with self._lock:
            found = next(
                (k for k in self._sessions if k.session and k.session.session_id == session_id),
                None,
            )
        if found is None or found.session is None:
            raise PanelError("no such session in this run")
        log = found.session.log
        if log.path is not None and not log.records:
            try:
                return found.character, log.path.read_bytes()
            except OSError as exc:
                raise PanelError(f"cannot read the log {log.path}: {exc.strerror}") from None
        return found.character, jsonl(list(log.records)).encode("utf-8")
