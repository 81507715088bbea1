"""A de-identified copy of a study's logs and exports, fit to share with other researchers.

What may identify a child or a session beyond the pseudonymous code goes: every calendar
date and clock time (``wall``, ``started_at``, the consent date, dates in file names, and
what dates a session indirectly: the git commit, the kernel release; times stay relative
to each session's start and a participant's sessions keep their order as
``session_index``), the experimenter codes (mapped to ``X1``, ``X2``… in the order they
first appear), free text typed by people or written by the machine (error messages, the
command line and its options with their paths, the ethics approval and funding lines) and
the session ids (renamed ``<participant>s01``…, so the copy cannot be matched with the
originals' file names). The exports (a combined CSV, a BIDS dataset) are made again from
the copy. The originals are only read. ``SHARING.md`` in the copy says all this.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from yolo_robot.errors import ExportError
from yolo_robot.events import EventType
from yolo_robot.log import read_log

__all__ = ["DROPPED_HEADER", "DROPPED_OS", "ShareResult", "deidentify", "share_study"]

#: Header fields dropped from the shared copy, and why (SHARING.md lists them).
DROPPED_HEADER: dict[str, str] = {
    "started_at": "the calendar date and clock time of the session",
    "consent_date": "a calendar date",
    "command": "the command line as typed (paths can hold names, dates)",
    "options": "every option as parsed (paths, log folders)",
    "robot_config": "the robot's configuration file path",
    "git": "the commit of the checkout it ran from (a commit has a date)",
}
#: Fields of the header's ``os`` table dropped: the kernel release dates the session too.
DROPPED_OS = ("release", "platform")
#: Fields of the header's ``study`` table dropped (free text that may hold names, dates).
DROPPED_STUDY = ("ethics_approval", "funding")
#: Event fields dropped everywhere: the wall-clock time of each event.
DROPPED_EVENT = ("wall",)


@dataclass
class ShareResult:
    """What ``share_study`` wrote, and the maps it applied (kept out of the copy)."""

    folder: Path
    logs: list[Path] = field(default_factory=list)
    exports: list[Path] = field(default_factory=list)
    experimenters: dict[str, str] = field(default_factory=dict)


def _free_text(r: dict[str, Any]) -> dict[str, Any]:
    """An event without the free text of its kind (messages): the kind of what happened
    stays, its words go."""
    kind = r.get("type")
    if kind == EventType.ERROR and "message" in r:
        r = {**r, "message": "[dropped: free text]"}
    if kind == EventType.DEVICE_ERROR and isinstance(r.get("error"), str):
        r = {**r, "error": str(r["error"]).split(":", 1)[0]}  # the exception's type only
    if kind == EventType.SESSION_END and str(r.get("reason", "")).startswith("error:"):
        r = {**r, "reason": "error: " + str(r["reason"])[6:].strip().split(":", 1)[0]}
    return r


def deidentify(
    records: Sequence[dict[str, Any]], session: str, index: int, experimenters: dict[str, str]
) -> list[dict[str, Any]]:
    """One log's events de-identified (see the module's docstring); ``experimenters`` maps
    codes to their shared names and grows as new codes are met."""
    out = []
    for record in records:
        r = {k: v for k, v in record.items() if k not in DROPPED_EVENT}
        if r.get("type") == EventType.SESSION_START:
            r = {k: v for k, v in r.items() if k not in DROPPED_HEADER}
            r["session_id"] = session
            r["session_index"] = index
            if isinstance(r.get("character_source"), str):  # a path keeps its file name
                r["character_source"] = Path(r["character_source"]).name
            code = r.get("experimenter")
            if code:
                r["experimenter"] = experimenters.setdefault(
                    str(code), f"X{len(experimenters) + 1}"
                )
            if isinstance(r.get("os"), dict):
                r["os"] = {k: v for k, v in r["os"].items() if k not in DROPPED_OS}
            study = r.get("study")
            if isinstance(study, dict):
                r["study"] = {k: v for k, v in study.items() if k not in DROPPED_STUDY}
            r["shared"] = "de-identified copy: see SHARING.md"
        out.append(_free_text(r))
    return out


def _sharing_md(result: ShareResult, sessions: int) -> str:
    header = "\n".join(f"    - `{k}`: {why}" for k, why in DROPPED_HEADER.items())
    os_fields = ", ".join(f"`{k}`" for k in DROPPED_OS)
    return f"""# A de-identified copy of a yolo-robot study

Made by `yolo-robot share` from {sessions} session log(s). The originals were only read.

## What was changed

- **No calendar date or clock time.** Every event's `wall` time is dropped; times are
  `t`, seconds from the start of its session. The session's start is gone; each
  participant's sessions keep their order: `session_index` 1, 2, … in the header, and
  file names `logs/<participant>/<participant>_s01.jsonl`, … carry no date.
- **Session ids renamed** `<participant>s01`, …: the copy cannot be matched with the
  original logs' names or ids. A session recorded without a participant code is shared
  as participant `anonymous`.
- **Experimenter codes mapped** to `X1`, `X2`, … in the order they first appear.
- **Header fields dropped:**
{header}
    - in the study's metadata: {", ".join(f"`{k}`" for k in DROPPED_STUDY)} (free text);
    - in the operating system's (`os`): {os_fields} (the kernel release dates the session).
- `character_source` keeps the file name only (a folder can hold a person's name).
- **Free text dropped:** error messages (`error` events: `message`), driver errors keep
  the exception's type only (`device_error`: `error`; `session_end`: `reason`).
- **Kept:** the participant codes (pseudonymous), condition, age or age band, assent, that
  a guardian consented (`guardian_consent`), the character as played (its TOML text is
  the stimulus, not a person's data), the scenario, the shape model's hash, the seed, the
  software versions, and every event of the session (touches, the sensor counts of the
  child's movement, shapes, behaviours, faults). A session re-runs from the copy
  (`yolo-robot replay LOG --rerun`) as from the original.

## What is here

- `logs/`: the de-identified logs.
- `study.csv`: one long table of every session (`yolo-robot export --to csv --combined`).
- `bids/`: a BIDS dataset (`acq_time` is `n/a`: there is no date to give).

ELAN and BORIS files are not part of the copy: both formats carry the date they were
made, and they belong beside a video, which is not shared. Made from the copy's logs with
`yolo-robot export`, they carry only the day they were made.
"""


def _checked_names(loaded: Sequence[tuple[str, str, list[dict[str, Any]], dict[str, Any]]]) -> None:
    """Refuse, before anything is written, a log whose participant id cannot name a file
    and a BIDS subject (``../../etc`` would write outside the copy): letters and digits,
    the one rule of BIDS labels."""
    from yolo_robot.research.study import StudyError, bids_label

    for _, log, _, head in loaded:
        who = head.get("participant_id") or "anonymous"
        try:
            bids_label("participant id", who)
        except StudyError as exc:
            raise ExportError(f"{log}: {exc}; nothing shared") from None


def share_study(logs: Iterable[Path], out: Path, *, force: bool = False) -> ShareResult:
    """Write the de-identified copy of ``logs`` (and its exports) into ``out``: into a
    private temporary folder beside it first, renamed to ``out`` when all is written, so a
    failure leaves no half copy."""
    import shutil
    import tempfile

    from yolo_robot.log import restrict_folder, restrict_mode
    from yolo_robot.research.exports import write_bids_dataset, write_csv
    from yolo_robot.research.model import session_from_records

    if out.exists() and any(out.iterdir()) and not force:
        raise ExportError(f"{out} exists and is not empty; not writing into it (use --force)")
    loaded = []
    for log in logs:
        records = list(read_log(log))
        head = records[0] if records[0].get("type") == EventType.SESSION_START else {}
        loaded.append((str(head.get("started_at") or ""), str(log), records, head))
    _checked_names(loaded)
    loaded.sort(key=lambda x: (_utc(x[0]), x[1]))  # in the order they started
    out.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))  # 0700
    try:
        restrict_folder(work)
        result = ShareResult(work)
        counts: dict[str, int] = {}
        shared_sessions = []
        for _, _, records, head in loaded:
            who = str(head.get("participant_id") or "anonymous")
            counts[who] = counts.get(who, 0) + 1
            name = f"{who}s{counts[who]:02d}"
            copy = deidentify(records, name, counts[who], result.experimenters)
            if copy and copy[0].get("type") == EventType.SESSION_START:
                copy[0]["participant_id"] = who  # a session without a code: "anonymous"
            path = work / "logs" / who / f"{who}_s{counts[who]:02d}.jsonl"
            for folder in (path.parent.parent, path.parent):
                if not folder.exists():
                    folder.mkdir()
                    restrict_folder(folder)
            path.write_text(
                "".join(
                    json.dumps(r, ensure_ascii=False, separators=(",", ":")) + "\n" for r in copy
                ),
                encoding="utf-8",
            )
            restrict_mode(path)
            result.logs.append(path)
            shared_sessions.append(session_from_records(copy, path))
        if shared_sessions:
            result.exports.append(write_csv(shared_sessions, work / "study.csv"))
            result.exports += write_bids_dataset(shared_sessions, work / "bids")
        sharing = work / "SHARING.md"
        sharing.write_text(_sharing_md(result, len(loaded)), encoding="utf-8")
        restrict_mode(sharing)
        result.exports.append(sharing)
        old = None
        if out.exists():  # empty, or replaced with --force: moved aside, removed once done
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old.", dir=out.parent))
            out.rename(old / out.name)
        work.rename(out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    moved = ShareResult(out, experimenters=result.experimenters)
    moved.logs = [out / p.relative_to(work) for p in result.logs]
    moved.exports = [out / p.relative_to(work) for p in result.exports]
    return moved


def _utc(stamp: str) -> str:
    from datetime import UTC, datetime

    try:
        when = datetime.fromisoformat(stamp)
    except ValueError:
        return stamp
    if when.tzinfo is None:
        when = when.astimezone()
    return when.astimezone(UTC).isoformat()
