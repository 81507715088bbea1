"""Exports of session logs: tidy CSV (R, pandas), BIDS events, BORIS observations, ELAN.

All exports share the tiers of ``model`` and one mapping to video time (``VideoSync``), so
an annotation lands on the same frame in every tool. Exports never replace a file unless
asked: a coder's edited ELAN file beside the video is work that cannot be regenerated.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from yolo_robot.errors import ExportError
from yolo_robot.research.model import Interval, SessionData, VideoSync, load_session
from yolo_robot.research.study import StudyError
from yolo_robot.research.study import bids_label as study_bids_label

__all__ = [
    "BIDS_COLUMNS",
    "CSV_COLUMNS",
    "SETUP_COLUMNS",
    "bids_label",
    "bids_paths",
    "export_logs",
    "tidy_rows",
    "write_bids",
    "write_bids_dataset",
    "write_csv",
]

#: The set-up of the session, on every CSV row (and in every other export's header).
SETUP_COLUMNS: tuple[str, ...] = (
    "participant",
    "session",
    "condition",
    "experimenter",
    "character",
    "character_sha256",
    "seed",
)
#: What every exported row says of its event, in the CSV and in BIDS alike.
_EVENT_COLUMNS: tuple[str, ...] = (
    "value",
    "role",
    "technique",
    "phase",
    "latency",
    "shape",
    "shape_confidence",
    "shape_window",
    "answered_with",
)
CSV_COLUMNS: tuple[str, ...] = (*SETUP_COLUMNS, "tier", "onset", "duration", *_EVENT_COLUMNS)
#: Columns of a BIDS events file (onset and duration first, as BIDS requires).
BIDS_COLUMNS: tuple[str, ...] = ("onset", "duration", "trial_type", *_EVENT_COLUMNS)
BIDS_VERSION = "1.9.0"
BIDS_TASK = "yolostory"


def _s(t: float) -> float:
    """Seconds rounded to the millisecond: the resolution of a video coder's tools."""
    return round(t, 3)


def _shape_fields(iv: Interval) -> tuple[str, Any, str, str]:
    """(shape, confidence, window, answered_with) of a shape or creativity interval."""
    d = iv.detail
    if iv.tier == "shape":
        return (iv.value, d.get("confidence"), str(d.get("window") or ""), "")
    if iv.tier == "behaviour" and d.get("shape"):
        return (
            str(d.get("shape")),
            d.get("shape_confidence"),
            str(d.get("shape_window") or ""),
            str(d.get("answered_with") or ""),
        )
    return ("", None, "", "")


def tidy_rows(session: SessionData, sync: VideoSync | None = None) -> list[dict[str, Any]]:
    """One row per interval, onset/duration in (video) seconds: R's and pandas' favourite.

    Every row carries the set-up (participant … seed) and the story phase at its onset;
    a value that does not apply is an empty cell, never a word such as ``none``.
    """
    sync = sync or VideoSync()
    setup = session.setup
    rows = []
    for iv in session.intervals:
        onset = sync(iv.onset)
        latency = iv.detail.get("latency")
        shape, confidence, window, answered = _shape_fields(iv)
        rows.append(
            {
                **{k: setup[k] for k in SETUP_COLUMNS},
                "tier": iv.tier,
                "onset": _s(onset),
                "duration": _s(sync(iv.end) - onset),
                "value": iv.value,
                "role": iv.role,
                "technique": iv.technique,
                "phase": "" if iv.phase == "none" else iv.phase,
                "latency": "" if latency is None else _s(float(latency)),
                "shape": shape,
                "shape_confidence": "" if confidence is None else confidence,
                "shape_window": window,
                "answered_with": answered,
            }
        )
    return rows


def write_csv(
    sessions: Sequence[SessionData],
    path: Path,
    sync: VideoSync | Sequence[VideoSync] | None = None,
) -> Path:
    """A long table: one row per interval of every session, set-up columns first.

    The ids are text: a session id of digits only must be read with ``dtype=str``
    (pandas) or ``colClasses`` (R); docs/study.md says so.
    """
    syncs = list(sync) if isinstance(sync, Sequence) else [sync or VideoSync()] * len(sessions)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS, lineterminator="\n")
        w.writeheader()
        for s, vs in zip(sessions, syncs, strict=True):
            w.writerows(tidy_rows(s, vs))
    return path


_LEVELS_ROLE = {
    "hello": "first touch",
    "goodbye": "end of story",
    "puppeteer": "while held",
    "idle": "nothing else due",
    "attention": "nobody touched the robot for the attention delay",
    "social": "response to a touch, from the social profile",
    "creativity": "response to a touch, from the creativity profile",
    "manual": "played by the experimenter",
}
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
    "role": {"Description": "Why a behaviour ran", "Levels": _LEVELS_ROLE},
    "technique": {
        "Description": "Creativity technique",
        "Levels": {
            "mirror": "answers the child's shape with the same shape",
            "contrast": "answers the child's shape with another shape",
        },
    },
    "phase": {"Description": "Story phase at the onset (n/a before and after the story)"},
    "latency": {
        "Description": "Response start minus the end of the touch it answers",
        "Units": "s",
    },
    "shape": {
        "Description": "shape rows: the recognised shape; creativity rows: the child's "
        "shape the response answered"
    },
    "shape_confidence": {"Description": "The recogniser's confidence in that shape (0-1)"},
    "shape_window": {
        "Description": "Which part of the touch the shape was recognised from "
        "(held: a window while held; release: at the release; gesture: the whole touch)"
    },
    "answered_with": {"Description": "creativity rows: the shape whose behaviour played"},
}


def bids_label(code: str, what: str = "participant id") -> str:
    """``code`` as a BIDS label (``research.study.bids_label``, the one rule): a code that
    is not one is refused rather than changed, so two codes can never map to one label."""
    try:
        return study_bids_label(what, code)
    except StudyError as exc:
        raise ExportError(f"{exc}; BIDS export refused") from None


def bids_paths(session: SessionData) -> tuple[str, str, Path]:
    """(sub label, ses label, events path relative to the dataset root)."""
    sub = bids_label(session.participant or "", "participant id")
    ses = bids_label(session.session_id, "session id")
    stem = f"sub-{sub}_ses-{ses}_task-{BIDS_TASK}_events"
    return sub, ses, Path(f"sub-{sub}") / f"ses-{ses}" / "beh" / f"{stem}.tsv"


def _na(value: Any) -> Any:
    return "n/a" if value in ("", None) else value


def _read_tsv(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def _write_tsv(path: Path, columns: Sequence[str], rows: Iterable[dict[str, Any]]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, delimiter="\t", lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([_na(r.get(c)) for c in columns])


def write_bids(session: SessionData, root: Path, sync: VideoSync | None = None) -> list[Path]:
    """One session's events table and JSON sidecar under ``root/sub-*/ses-*/beh/``.

    The sidecar describes the columns and holds the set-up (``YoloSetup``: character and
    its hash, seed, experimenter, condition…); empty cells are ``n/a``.
    """
    _, _, rel = bids_paths(session)
    tsv = root / rel
    sidecar = tsv.with_suffix(".json")
    tsv.parent.mkdir(parents=True, exist_ok=True)
    rows = sorted(tidy_rows(session, sync), key=lambda r: (r["onset"], r["tier"]))
    for r in rows:
        r["trial_type"] = r["tier"]
    _write_tsv(tsv, BIDS_COLUMNS, rows)
    meta = {
        **_BIDS_DESCRIPTION,
        "TaskName": BIDS_TASK,
        "YoloSetup": {
            **session.setup,
            "video_offset_s": (sync or VideoSync()).offset,
            "video_scale": (sync or VideoSync()).scale,
        },
    }
    sidecar.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    return [tsv, sidecar]


def _dataset_files(root: Path, sessions: Sequence[SessionData]) -> list[Path]:
    """dataset_description.json, README, participants.tsv/.json and each participant's
    sessions.tsv, merged with what the folder already holds (a dataset grows)."""
    from yolo_robot import __version__

    root.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    desc = root / "dataset_description.json"
    if not desc.exists():
        desc.write_text(
            json.dumps(
                {
                    "Name": "YOLO robot story sessions",
                    "BIDSVersion": BIDS_VERSION,
                    "DatasetType": "raw",
                    "GeneratedBy": [{"Name": "yolo-robot", "Version": __version__}],
                },
                indent=2,
            )
            + "\n",
            encoding="utf-8",
        )
        written.append(desc)
    readme = root / "README"
    if not readme.exists():
        readme.write_text(
            "Sessions of children playing with the YOLO robot, exported by yolo-robot from "
            "its session logs.\nEach sub-*/ses-*/beh/*_events.tsv holds one session's "
            "intervals (robot behaviours, touches, shapes, story phases, sync flashes);\n"
            "its JSON sidecar describes the columns and the session's set-up (YoloSetup).\n",
            encoding="utf-8",
        )
        written.append(readme)
    parts = root / "participants.tsv"
    known = {r["participant_id"]: r for r in _read_tsv(parts)}
    for s in sessions:
        sub, _, _ = bids_paths(s)
        known.setdefault(f"sub-{sub}", {"participant_id": f"sub-{sub}"})
    _write_tsv(parts, ("participant_id",), [known[k] for k in sorted(known)])
    (root / "participants.json").write_text(
        json.dumps(
            {"participant_id": {"Description": "pseudonymous participant code (sub-<code>)"}},
            indent=2,
        )
        + "\n",
        encoding="utf-8",
    )
    written += [parts, root / "participants.json"]
    by_sub: dict[str, list[SessionData]] = {}
    for s in sessions:
        by_sub.setdefault(bids_paths(s)[0], []).append(s)
    columns = ("session_id", "acq_time", *SETUP_COLUMNS[2:])
    for sub, group in by_sub.items():
        path = root / f"sub-{sub}" / f"sub-{sub}_sessions.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        rows = {r["session_id"]: r for r in _read_tsv(path)}
        for s in group:
            acq = str(s.header.get("started_at") or "")[:19]
            rows[f"ses-{bids_paths(s)[1]}"] = {
                "session_id": f"ses-{bids_paths(s)[1]}",
                "acq_time": acq,
                **{k: s.setup[k] for k in SETUP_COLUMNS[2:]},
            }
        _write_tsv(path, columns, [rows[k] for k in sorted(rows)])
        written.append(path)
    return written


def write_bids_dataset(
    sessions: Sequence[SessionData],
    root: Path,
    sync: VideoSync | Sequence[VideoSync] | None = None,
) -> list[Path]:
    """A BIDS dataset at ``root``: its description, participants, per-participant sessions
    table, and per session ``sub-<p>/ses-<id>/beh/..._events.tsv`` with its sidecar."""
    syncs = list(sync) if isinstance(sync, Sequence) else [sync or VideoSync()] * len(sessions)
    for s in sessions:
        bids_paths(s)  # refuse bad labels before writing anything
    written = _dataset_files(root, sessions)
    for s, vs in zip(sessions, syncs, strict=True):
        written.extend(write_bids(s, root, vs))
    return written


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
    combined: bool = False,
) -> list[Path]:
    """Export each log as ``to`` (elan, boris / boris-project, csv, bids); returns the
    files written. A BORIS project is one file per log (one observation each), so that
    deleting a participant's data never has to edit a file shared with another child.
    ``bids`` writes (or adds to) one dataset at ``out`` (default: ``./bids``); ``csv``
    with ``combined`` one long table of every log (``out``: a file name ending in .csv,
    or a folder for ``sessions.csv``)."""
    from yolo_robot.research.participants import record_export

    logs = list(logs)
    loaded = []
    for log in logs:
        session = load_session(log)
        sync = (
            VideoSync.from_marks(session, *sync_marks)
            if sync_marks is not None
            else VideoSync(offset)
        )
        loaded.append((log, session, sync))
    written: list[Path] = []
    if to == "bids":
        root = out or Path("bids")
        for _, s, _ in loaded:
            _, _, rel = bids_paths(s)
            for ext in (".tsv", ".json"):
                _target(root / rel.with_suffix(ext), force)
        files = write_bids_dataset([s for _, s, _ in loaded], root, [v for _, _, v in loaded])
        for log, s, _ in loaded:
            sub, _, rel = bids_paths(s)
            sessions_table = root / f"sub-{sub}" / f"sub-{sub}_sessions.tsv"
            for path in (root / rel, (root / rel).with_suffix(".json"), sessions_table):
                record_export(log, to, path)  # this participant's alone: deleted with them
            record_export(log, "bids-dataset", root / "participants.tsv")  # shared: named
        return files
    if to == "csv" and combined:
        target = (
            out
            if out is not None and out.suffix == ".csv"
            else (out or Path(".")) / ("sessions.csv")
        )
        write_csv([s for _, s, _ in loaded], _target(target, force), [v for _, _, v in loaded])
        for log, _, _ in loaded:
            record_export(log, "csv-combined", target)  # several children: never deleted
        return [target]
    for log, session, sync in loaded:
        before = len(written)
        folder = out or (video.parent if video is not None and to == "elan" else log.parent)
        stem = log.stem
        if to == "csv":
            written.append(write_csv([session], _target(folder / f"{stem}.csv", force), sync))
        elif to in ("boris", "boris-project"):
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
            record_export(log, "boris-project" if to == "boris" else to, path)
    return written
