"""Exports of session logs: tidy CSV (R, pandas), BIDS events, BORIS observations, ELAN.

All exports share the tiers of ``model`` and one mapping to video time (``VideoSync``), so
an annotation lands on the same frame in every tool. Exports never replace a file unless
asked: a coder's edited ELAN file beside the video is work that cannot be regenerated.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from yolo_robot.errors import ExportError
from yolo_robot.events import Key
from yolo_robot.log import private_dirs, restrict_mode, restrict_written
from yolo_robot.research.model import Interval, SessionData, Tier, VideoSync, load_session
from yolo_robot.research.study import StudyError
from yolo_robot.research.study import bids_label as study_bids_label
from yolo_robot.vocab import Role

__all__ = [
    "BIDS_COLUMNS",
    "CSV_COLUMNS",
    "SETUP_COLUMNS",
    "bids_label",
    "bids_paths",
    "export_logs",
    "session_labels",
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
#: The child's age (years or band) and assent, from the study metadata: last in the CSV,
#: so that scripts reading the earlier columns by position keep working.
PARTICIPANT_COLUMNS: tuple[str, ...] = ("age", "assent")
CSV_COLUMNS: tuple[str, ...] = (
    *SETUP_COLUMNS,
    "tier",
    "onset",
    "duration",
    *_EVENT_COLUMNS,
    *PARTICIPANT_COLUMNS,
)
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
    if iv.tier == Tier.SHAPE:
        return (iv.value, d.get(Key.CONFIDENCE), str(d.get("window") or ""), "")
    if iv.tier == Tier.BEHAVIOR and d.get("shape"):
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
                **{k: setup[k] for k in PARTICIPANT_COLUMNS},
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
    restrict_mode(path)
    return path


_LEVELS_ROLE = {
    Role.HELLO: "first touch",
    Role.GOODBYE: "end of story",
    Role.PUPPETEER: "while held",
    Role.IDLE: "nothing else due",
    Role.ATTENTION: "nobody touched the robot for the attention delay",
    Role.SOCIAL: "response to a touch, from the social profile",
    Role.CREATIVITY: "response to a touch, from the creativity profile",
    Role.MANUAL: "played by the experimenter",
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
            "fault": "a fault of the robot: its sensor lost (a span), reports dropped, late "
            "ticks, a driver error (instants, duration 0)",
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
        "Description": "Response start minus the end of the touch it answers (social and "
        "creativity rows; n/a on rows that answer no touch)",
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
    if not code:
        raise ExportError(
            f"the session has no {what}, and BIDS names each subject by it: record sessions"
            " with --participant (P07, say), or `yolo-robot share` the log (its copy calls"
            " it anonymous); BIDS export refused"
        )
    try:
        return study_bids_label(what, code)
    except StudyError as exc:
        raise ExportError(f"{exc}; BIDS export refused") from None


def bids_paths(session: SessionData, ses: str) -> tuple[str, str, Path]:
    """(sub label, ses label, events path relative to the dataset root); ``ses`` is the
    session's ordinal label in the dataset (``01``: see `session_labels`)."""
    sub = bids_label(session.participant or "", "participant id")
    stem = f"sub-{sub}_ses-{ses}_task-{BIDS_TASK}_events"
    return sub, ses, Path(f"sub-{sub}") / f"ses-{ses}" / "beh" / f"{stem}.tsv"


def session_labels(root: Path, sessions: Sequence[SessionData]) -> dict[str, str]:
    """session id → ordinal ``ses-`` label per participant (``01``, ``02``… by start time).

    A session already in the dataset keeps its label (its row of ``sessions.tsv`` maps
    the label to the session id); new ones are numbered after the highest there.
    """
    labels: dict[str, str] = {}
    by_sub: dict[str, list[SessionData]] = {}
    for s in sessions:
        by_sub.setdefault(bids_label(s.participant or "", "participant id"), []).append(s)
    for sub, group in by_sub.items():
        known = {
            r.get(_SES_ID, ""): r.get("session_id", "")[4:]
            for r in _read_tsv(root / f"sub-{sub}" / f"sub-{sub}_sessions.tsv")
        }
        used = [int(v) for v in known.values() if v.isdigit() and len(v) <= 4]
        n = max(used, default=0)
        for s in sorted(group, key=_started_utc):
            if s.session_id in known:
                labels[s.session_id] = known[s.session_id]
            elif s.session_id not in labels:
                n += 1
                labels[s.session_id] = f"{n:02d}"
    return labels


def _started_utc(session: SessionData) -> str:
    """The session's start as BIDS ``acq_time`` in UTC (``2026-05-14T08:15:02.431000Z``)."""
    raw = str(session.header.get("started_at") or "")
    try:
        when = datetime.fromisoformat(raw)
    except ValueError:
        return ""
    if when.tzinfo is None:
        when = when.astimezone()  # a naive stamp was local time
    return when.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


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


#: The column of sessions.tsv that keeps the log's own (random) session id.
_SES_ID = "yolo_session_id"
#: participants.tsv: column → (header field, its description): declared once, the table
#: and its JSON sidecar are written from it.
PARTICIPANT_FIELDS: dict[str, tuple[str, dict[str, Any]]] = {
    "age": ("age_years", {"Description": "age of the child in years", "Units": "year"}),
    "age_band": ("age_band", {"Description": "age band in years (when no exact age)"}),
    "assent": (
        "assent",
        {
            "Description": "did the child agree to take part",
            "Levels": {"yes": "assented", "no": "did not assent", "not-asked": "not asked"},
        },
    ),
    "guardian_consent": (
        "guardian_consent",
        {"Description": "a parent or guardian gave informed consent", "Levels": {"yes": "yes"}},
    ),
    "consent_date": ("consent_date", {"Description": "the day consent was given (YYYY-MM-DD)"}),
}
#: sessions.tsv: column → description (session_id and acq_time first, as BIDS has them).
SESSION_FIELDS: dict[str, str] = {
    "session_id": "ordinal session label of the participant (ses-01, ses-02... by start time)",
    "acq_time": "when the session started, UTC",
    _SES_ID: "the session id in the yolo-robot log (its header's session_id)",
    "condition": "study condition",
    "experimenter": "experimenter code",
    "character": "the robot's character",
    "character_sha256": "SHA-256 of the character as played (its canonical TOML)",
    "seed": "random seed of the session",
}


def write_bids(
    session: SessionData, root: Path, sync: VideoSync | None = None, ses: str = "01"
) -> list[Path]:
    """One session's events table and JSON sidecar under ``root/sub-*/ses-*/beh/``.

    The sidecar describes the columns and holds the set-up (``YoloSetup``: character and
    its hash, seed, experimenter, condition…); empty cells are ``n/a``.
    """
    _, _, rel = bids_paths(session, ses)
    tsv = root / rel
    sidecar = tsv.with_suffix(".json")
    private_dirs(tsv.parent)
    rows = sorted(tidy_rows(session, sync), key=lambda r: (r["onset"], r["tier"]))
    for r in rows:
        r["trial_type"] = r["tier"]
    _write_tsv(tsv, BIDS_COLUMNS, rows)
    meta = {
        **_BIDS_DESCRIPTION,
        "YoloSetup": {
            "Description": "the session's set-up (not a column)",
            **session.setup,
            "video_offset_s": (sync or VideoSync()).offset,
            "video_scale": (sync or VideoSync()).scale,
        },
    }
    sidecar.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    return [tsv, sidecar]


def _study_meta(sessions: Sequence[SessionData]) -> dict[str, Any]:
    """The study metadata of the latest session that has any (its header's ``study``)."""
    for s in sorted(sessions, key=_started_utc, reverse=True):
        study = s.header.get("study")
        if isinstance(study, dict) and any(study.get(k) for k in ("name", "authors")):
            return study
    return {}


def _description(sessions: Sequence[SessionData], old: dict[str, Any]) -> dict[str, Any]:
    """dataset_description.json from the study metadata (what a study file gives)."""
    from yolo_robot import __version__

    study = _study_meta(sessions)
    desc: dict[str, Any] = {
        "Name": "YOLO robot story sessions",
        "BIDSVersion": BIDS_VERSION,
        "DatasetType": "raw",
        **{k: v for k, v in old.items() if k not in ("BIDSVersion", "GeneratedBy")},
    }
    given = {
        "Name": study.get("name"),
        "Authors": study.get("authors") or None,
        "License": study.get("license"),
        "EthicsApprovals": [study["ethics_approval"]] if study.get("ethics_approval") else None,
        "Funding": [study["funding"]] if study.get("funding") else None,
    }
    desc.update({k: v for k, v in given.items() if v})
    desc["GeneratedBy"] = [{"Name": "yolo-robot", "Version": __version__}]
    return desc


def _write_json(path: Path, data: Any) -> Path:
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return path


def _dataset_files(
    root: Path, sessions: Sequence[SessionData], labels: dict[str, str]
) -> list[Path]:
    """dataset_description.json, README, participants.tsv/.json and each participant's
    sessions.tsv/.json, merged with what the folder already holds (a dataset grows)."""
    private_dirs(root)
    desc = root / "dataset_description.json"
    old = json.loads(desc.read_text(encoding="utf-8")) if desc.exists() else {}
    written = [_write_json(desc, _description(sessions, old if isinstance(old, dict) else {}))]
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
    for s in sorted(sessions, key=_started_utc):  # the latest session's values win
        sub = bids_label(s.participant or "", "participant id")
        row = known.setdefault(f"sub-{sub}", {"participant_id": f"sub-{sub}"})
        for column, (key, _) in PARTICIPANT_FIELDS.items():
            if s.header.get(key) not in (None, ""):
                row[column] = s.header[key]
    _write_tsv(parts, ("participant_id", *PARTICIPANT_FIELDS), [known[k] for k in sorted(known)])
    written.append(parts)
    written.append(
        _write_json(
            root / "participants.json",
            {
                "participant_id": {"Description": "pseudonymous participant code (sub-<code>)"},
                **{column: d for column, (_, d) in PARTICIPANT_FIELDS.items()},
            },
        )
    )
    by_sub: dict[str, list[SessionData]] = {}
    for s in sessions:
        by_sub.setdefault(bids_paths(s, labels[s.session_id])[0], []).append(s)
    for sub, group in by_sub.items():
        path = root / f"sub-{sub}" / f"sub-{sub}_sessions.tsv"
        private_dirs(path.parent)
        rows = {r["session_id"]: r for r in _read_tsv(path)}
        for s in group:
            label = f"ses-{labels[s.session_id]}"
            rows[label] = {
                "session_id": label,
                "acq_time": _started_utc(s),
                _SES_ID: s.session_id,
                **{k: s.setup[k] for k in SETUP_COLUMNS[2:]},
            }
        _write_tsv(path, tuple(SESSION_FIELDS), [rows[k] for k in sorted(rows)])
        written.append(path)
        written.append(
            _write_json(
                path.with_suffix(".json"),
                {column: {"Description": d} for column, d in SESSION_FIELDS.items()},
            )
        )
    return written


def write_bids_dataset(
    sessions: Sequence[SessionData],
    root: Path,
    sync: VideoSync | Sequence[VideoSync] | None = None,
) -> list[Path]:
    """A BIDS dataset at ``root``: its description, participants, per-participant sessions
    table, and per session ``sub-<p>/ses-<n>/beh/..._events.tsv`` with its sidecar."""
    syncs = list(sync) if isinstance(sync, Sequence) else [sync or VideoSync()] * len(sessions)
    labels = session_labels(root, sessions)  # refuses bad labels before writing anything
    written = _dataset_files(root, sessions, labels)
    for s, vs in zip(sessions, syncs, strict=True):
        written.extend(write_bids(s, root, vs, labels[s.session_id]))
    restrict_written(written)
    return written


def _warn(message: str) -> None:
    import sys

    print(f"yolo-robot: warning: {message}", file=sys.stderr)


def _target(path: Path, force: bool) -> Path:
    if path.exists() and not force:
        raise ExportError(f"{path} exists; not replacing it (use --force)")
    private_dirs(path.parent)
    return path


def record_export(log: Path, kind: str, path: Path) -> None:
    """``participants.record_export``, its manifest (a list of where a child's data went)
    given the logs' mode."""
    from yolo_robot.research.participants import MANIFEST_SUFFIX
    from yolo_robot.research.participants import record_export as record

    record(log, kind, path)
    restrict_written([log.with_name(log.stem + MANIFEST_SUFFIX)])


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
    logs = list(logs)
    loaded = []
    length = None
    if sync_marks is not None and video is not None:
        from yolo_robot.research.boris import probe_media

        media = probe_media(video)  # ffprobe, when installed
        length = None if media is None else float(media["length"])
    for log in logs:
        session = load_session(log)
        if to == "bids":  # its folder names: refused here, naming the log, before writing
            try:
                bids_label(session.participant or "", "participant id")
            except ExportError as exc:
                raise ExportError(f"{log}: {exc}") from None
        sync = (
            VideoSync.from_marks(session, *sync_marks, video_length=length, warn=_warn)
            if sync_marks is not None
            else VideoSync(offset)
        )
        loaded.append((log, session, sync))
    written: list[Path] = []
    if to == "bids":
        root = out or Path("bids")
        labels = session_labels(root, [s for _, s, _ in loaded])
        for _, s, _ in loaded:
            _, _, rel = bids_paths(s, labels[s.session_id])
            for ext in (".tsv", ".json"):
                _target(root / rel.with_suffix(ext), force)
        files = write_bids_dataset([s for _, s, _ in loaded], root, [v for _, _, v in loaded])
        for log, s, _ in loaded:
            sub, _, rel = bids_paths(s, labels[s.session_id])
            sessions_table = root / f"sub-{sub}" / f"sub-{sub}_sessions.tsv"
            for path in (
                root / rel,
                (root / rel).with_suffix(".json"),
                sessions_table,
                sessions_table.with_suffix(".json"),
            ):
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
        unseen = sum(not sync.sees(iv) for iv in session.intervals)
        if unseen and to in ("elan", "boris", "boris-project"):
            _warn(
                f"{log}: {unseen} annotation(s) ended before the video started (video time "
                f"{sync(0.0):g} s at session time 0): left out of the {to} export"
            )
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
        restrict_written(written[before:])
        for path in written[before:]:  # so that deleting the participant finds them
            record_export(log, "boris-project" if to == "boris" else to, path)
    return written
