"""Exports of session logs: tidy CSV (R, pandas), BIDS events, BORIS observations, ELAN.

All exports share the tiers of ``model`` and one mapping to video time (``VideoSync``), so
an annotation lands on the same frame in every tool. Exports never replace a file unless
asked: a coder's edited ELAN file beside the video is work that cannot be regenerated.
"""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from yolo_robot.errors import ExportError
from yolo_robot.research.model import Interval, SessionData, VideoSync, load_session
from yolo_robot.research.study import StudyError, bids_label, is_bids_label

__all__ = [
    "BORIS_COLUMNS",
    "CSV_COLUMNS",
    "ExportError",
    "bids_stem",
    "boris_rows",
    "check_boris",
    "export_logs",
    "tidy_rows",
    "write_bids",
    "write_boris",
    "write_csv",
]

CSV_COLUMNS: tuple[str, ...] = (
    "participant",
    "session",
    "condition",
    "tier",
    "onset",
    "duration",
    "value",
    "role",
    "technique",
    "phase",
    "latency",
)
#: The columns of a BORIS event file, in order (Status: START/STOP pairs, or POINT).
BORIS_COLUMNS: tuple[str, ...] = ("Time", "Subject", "Behavior", "Modifiers", "Comment", "Status")
_BORIS_STATUS = ("START", "STOP", "POINT")


def _s(t: float) -> float:
    """Seconds rounded to the millisecond: the resolution of a video coder's tools."""
    return round(t, 3)


def tidy_rows(session: SessionData, sync: VideoSync | None = None) -> list[dict[str, Any]]:
    """One row per interval, onset/duration in (video) seconds: R's and pandas' favourite."""
    sync = sync or VideoSync()
    rows = []
    for iv in session.intervals:
        onset = sync(iv.onset)
        latency = iv.detail.get("latency")
        rows.append(
            {
                "participant": session.participant,
                "session": session.session_id,
                "condition": session.condition,
                "tier": iv.tier,
                "onset": _s(onset),
                "duration": _s(sync(iv.end) - onset),
                "value": iv.value,
                "role": iv.role,
                "technique": iv.technique,
                "phase": iv.phase,
                "latency": "" if latency is None else _s(float(latency)),
            }
        )
    return rows


def write_csv(sessions: Sequence[SessionData], path: Path, sync: VideoSync | None = None) -> Path:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for s in sessions:
            w.writerows(tidy_rows(s, sync))
    return path


_BIDS_DESCRIPTION: dict[str, Any] = {
    "onset": {"Description": "Start, seconds from the video (or session) start", "Units": "s"},
    "duration": {"Description": "Length of the interval", "Units": "s"},
    "trial_type": {
        "Description": "The tier",
        "Levels": {
            "phase": "story-arc phase of the robot's story clock",
            "behaviour": "a behaviour the robot played",
            "touch": "the child held the robot",
            "shape": "a movement shape recognised from the child's manipulation",
            "sync": "a video-sync flash of the robot's lights",
        },
    },
    "value": {"Description": "Behaviour name, shape, phase or sync flash"},
    "role": {
        "Description": "Why a behaviour ran",
        "Levels": {
            "hello": "first touch",
            "goodbye": "end of story",
            "puppeteer": "while held",
            "idle": "nothing else due",
            "attention": "nobody touched the robot for the attention delay",
            "social": "response to a touch, from the social profile",
            "creativity": "response to a touch, from the creativity profile",
            "manual": "played by the experimenter",
        },
    },
    "technique": {"Description": "Creativity technique", "Levels": {"mirror": "", "contrast": ""}},
    "phase": {"Description": "Story phase when the interval began"},
    "latency": {
        "Description": "Response start minus the end of the touch it answers",
        "Units": "s",
    },
}


def bids_stem(session: SessionData) -> str:
    """``sub-<participant>_ses-<session>_task-yolostory_events``.

    The codes must already be BIDS labels (``research.study.bids_label``): a code such as
    ``P-07`` is refused with an error rather than turned into another child's label.
    """
    try:
        # "na" cannot be a participant's code: codes have a digit (research.study).
        sub = bids_label("participant id", session.participant or "na")
    except StudyError as exc:
        where = session.path if session.path is not None else "session"
        raise ExportError(f"{where}: {exc}; BIDS export refused") from None
    # Session ids are 12 hex digits; a schema-1 log's file stem is made alphanumeric.
    ses = session.session_id
    if not is_bids_label(ses):
        ses = re.sub(r"[^A-Za-z0-9]", "", ses) or "na"
    return f"sub-{sub}_ses-{ses}_task-yolostory_events"


def write_bids(session: SessionData, folder: Path, sync: VideoSync | None = None) -> list[Path]:
    """The BIDS events table and its JSON sidecar; empty cells are n/a."""
    stem = bids_stem(session)
    folder.mkdir(parents=True, exist_ok=True)
    tsv, sidecar = folder / f"{stem}.tsv", folder / f"{stem}.json"
    cols = ("onset", "duration", "trial_type", "value", "role", "technique", "phase", "latency")
    with tsv.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, delimiter="\t", lineterminator="\n")
        w.writerow(cols)
        rows = sorted(tidy_rows(session, sync), key=lambda r: (r["onset"], r["tier"]))
        for r in rows:
            r["trial_type"] = r["tier"]
            w.writerow(["n/a" if r[c] in ("", None) else r[c] for c in cols])
    sidecar.write_text(json.dumps(_BIDS_DESCRIPTION, indent=2) + "\n", encoding="utf-8")
    return [tsv, sidecar]


def _boris_code(iv: Interval) -> tuple[str, str, str, str]:
    """(subject, behaviour code, modifiers, comment) of one interval."""
    if iv.tier == "behaviour":
        mods = "|".join(x for x in (iv.technique, iv.phase) if x and x != "none")
        return ("robot", iv.role or "behaviour", mods, iv.value)
    if iv.tier == "touch":
        return ("child", "touch", "", "")
    if iv.tier == "shape":
        return ("child", "shape", iv.value, f"confidence {iv.detail.get('confidence')}")
    if iv.tier == "phase":
        return ("story", "phase", iv.value, "")
    return ("robot", "sync", str(iv.detail.get("which") or ""), iv.value)


def boris_rows(session: SessionData, sync: VideoSync | None = None) -> list[list[str]]:
    """BORIS events: a state (behaviour, touch, phase, shape window) as a START and a STOP
    row of the same subject and code; a sync flash as a POINT at its onset."""
    sync = sync or VideoSync()
    events: list[tuple[float, int, list[str]]] = []
    for iv in session.intervals:
        subject, code, mods, comment = _boris_code(iv)
        start = _s(sync(iv.onset))
        if iv.tier == "sync":
            events.append((start, 1, [f"{start:.3f}", subject, code, mods, comment, "POINT"]))
            continue
        stop = max(_s(sync(iv.end)), start)
        events.append((start, 1, [f"{start:.3f}", subject, code, mods, comment, "START"]))
        events.append((stop, 0, [f"{stop:.3f}", subject, code, mods, comment, "STOP"]))
    # a STOP sorts before a START at the same time: BORIS toggles a state by its code
    events.sort(key=lambda e: (e[0], e[1]))
    return [row for _, _, row in events]


def write_boris(session: SessionData, path: Path, sync: VideoSync | None = None) -> Path:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, delimiter="\t", lineterminator="\n")
        w.writerow(BORIS_COLUMNS)
        w.writerows(boris_rows(session, sync))
    return path


def check_boris(path: Path) -> list[str]:
    """The checks BORIS applies when it imports events: the expected columns, a number for
    every time, times in order, a code for every row, and every state started is stopped
    (and not started twice). Returns the problems found (empty: importable)."""
    problems: list[str] = []
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f, delimiter="\t"))
    if not rows or tuple(rows[0]) != BORIS_COLUMNS:
        return [f"header must be {', '.join(BORIS_COLUMNS)}; got {rows[0] if rows else None}"]
    open_states: dict[tuple[str, str], int] = {}
    last = -1.0
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(BORIS_COLUMNS):
            problems.append(f"line {n}: {len(row)} columns")
            continue
        time_, subject, code, _mods, _comment, status = row
        try:
            t = float(time_)
        except ValueError:
            problems.append(f"line {n}: time {time_!r} is not a number")
            continue
        if t < last:
            problems.append(f"line {n}: time {t} before {last}")
        last = t
        if not code:
            problems.append(f"line {n}: no behaviour code")
        if status not in _BORIS_STATUS:
            problems.append(f"line {n}: status {status!r}")
        key = (subject, code)
        if status == "START":
            if key in open_states:
                problems.append(
                    f"line {n}: {key} started again (open since line {open_states[key]})"
                )
            open_states[key] = n
        elif status == "STOP" and open_states.pop(key, None) is None:
            problems.append(f"line {n}: {key} stopped but not started")
    problems.extend(f"line {n}: {key} never stopped" for key, n in open_states.items())
    return problems


def _target(path: Path, force: bool) -> Path:
    if path.exists() and not force:
        raise ExportError(f"{path} exists; not replacing it (use --force)")
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def export_logs(
    logs: Iterable[Path],
    to: str,
    *,
    out: Path | None = None,
    video: Path | None = None,
    offset: float = 0.0,
    sync_marks: tuple[float, float] | None = None,
    force: bool = False,
) -> list[Path]:
    """Export each log as ``to`` (elan, boris, boris-project, csv, bids); returns the
    files written. A BORIS project is one file per log (one observation each), so that
    deleting a participant's data never has to edit a file shared with another child."""
    from yolo_robot.research.participants import record_export

    written: list[Path] = []
    for log in logs:
        before = len(written)
        session = load_session(log)
        sync = (
            VideoSync.from_marks(session, *sync_marks)
            if sync_marks is not None
            else VideoSync(offset)
        )
        folder = out or (video.parent if video is not None and to == "elan" else log.parent)
        stem = log.stem
        if to == "csv":
            written.append(write_csv([session], _target(folder / f"{stem}.csv", force), sync))
        elif to == "bids":
            for ext in (".tsv", ".json"):
                _target(folder / f"{bids_stem(session)}{ext}", force)
            written.extend(write_bids(session, folder, sync))
        elif to == "boris":
            written.append(write_boris(session, _target(folder / f"{stem}.boris.tsv", force), sync))
        elif to == "boris-project":
            from yolo_robot.research.boris import write_boris_project

            target = _target(folder / f"{stem}.boris", force)
            written.append(write_boris_project([session], target, sync, video=video))
        elif to == "elan":
            from yolo_robot.research.elan import write_eaf

            name = (video.stem if video is not None else stem) + ".eaf"
            written.append(write_eaf(session, _target(folder / name, force), sync, video=video))
        else:
            raise ExportError(f"unknown export format {to!r}")
        for path in written[before:]:  # so that deleting the participant finds them
            record_export(log, to, path)
    return written
