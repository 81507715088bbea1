"""Find and delete a participant's files (a child's right to have data erased).

A file is a participant's when its own content says so, never because of its name (names
are chosen by people: ``day1.jsonl`` and ``day1.p08.jsonl`` are two children's):

- a session log by its header's ``participant_id`` (read by ``log.read_header``);
- an export (ELAN, BORIS, CSV) by the participant and session ids it holds: it goes only
  when every one of them is this participant's (and no other participant's log claims
  the session); a file that also holds another child's data is kept and named, for a
  person to regenerate;
- a BIDS dataset's files by the ``sub-<code>`` label the dataset records: the
  ``sub-<code>/`` folder goes, ``participants.tsv`` is rewritten without that row.

Where to look: the log folder and the ``also`` folders, recursively, and every path the
export records beside the participant's logs name (``<log stem>.exports``: an ELAN file
beside a video, a CSV on a USB drive), each checked against the file it names. A file
that only *mentions* the participant (a report, a table made by hand) is never deleted:
it is reported (``leftovers``) for a person to edit or regenerate.
"""

from __future__ import annotations

import csv
import json
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from yolo_robot.errors import LogError
from yolo_robot.log import read_header
from yolo_robot.research.study import is_bids_label

__all__ = [
    "Deletion",
    "Item",
    "Plan",
    "carry_out",
    "delete_participant",
    "find_sessions_by_participant",
    "leftovers",
    "participant_files",
    "plan_deletion",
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
#: Exports whose content names the participant and session of each part they hold.
_EXPORT_SUFFIXES = frozenset({".eaf", ".csv", ".boris"})
_BIDS_PARTICIPANTS = "participants.tsv"

Owners = frozenset[tuple[str, str]]  # (participant id, session id) pairs a file holds


def _session_of(log: Path, head: dict[str, object]) -> str:
    """The session id exports carry (``SessionData.session_id``: the stem for old logs)."""
    return str(head.get("session_id") or log.stem)


def _participant_of(head: dict[str, object]) -> str:
    pid = head.get("participant_id")
    return str(pid) if pid else ""


@dataclass
class _Logs:
    """The session logs found: path → header, and what could not be read."""

    heads: dict[Path, dict[str, object]] = field(default_factory=dict)
    unreadable: dict[Path, str] = field(default_factory=dict)

    def add(self, log: Path) -> None:
        log = log.resolve()
        if log in self.heads or log in self.unreadable:
            return
        try:
            self.heads[log] = read_header(log)
        except LogError as exc:
            self.unreadable[log] = "; ".join(exc.problems)

    def of(self, participant: str) -> list[Path]:
        return sorted(p for p, h in self.heads.items() if _participant_of(h) == participant)

    def claims(self) -> dict[str, set[str]]:
        """session id → the participants whose logs hold it (two: a copied, edited log)."""
        out: dict[str, set[str]] = {}
        for p, h in self.heads.items():
            out.setdefault(_session_of(p, h), set()).add(_participant_of(h))
        return out


def _files(folders: Iterable[Path]) -> list[Path]:
    found: set[Path] = set()
    for folder in folders:
        if folder.is_dir():
            found.update(p.resolve() for p in folder.rglob("*") if p.is_file())
    return sorted(found)


def find_sessions_by_participant(
    folder: Path, skipped: Callable[[LogError], None] | None = None
) -> dict[str, list[Path]]:
    """participant id ("" for none) → the session logs under ``folder``; a ``.jsonl`` that
    is not a session log is left out (and handed to ``skipped``, which says so)."""
    found: dict[str, list[Path]] = {}
    for log in sorted(folder.rglob("*.jsonl")):
        try:
            head = read_header(log)
        except LogError as exc:
            if skipped is not None:
                skipped(exc)
            continue
        found.setdefault(_participant_of(head), []).append(log)
    return found


def session_ids(logs: Iterable[Path]) -> list[str]:
    """The session ids of ``logs`` (what exports made from them carry)."""
    out = []
    for log in logs:
        try:
            out.append(_session_of(log, read_header(log)))
        except LogError:
            continue
    return out


def _small(path: Path) -> bool:
    try:
        return path.stat().st_size <= _MAX_SCAN_BYTES
    except OSError:
        return False


def _eaf_owners(path: Path) -> Owners | None:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return None
    props = {p.get("NAME"): p.text or "" for p in root.iter("PROPERTY")}
    if "yolo:session_id" not in props:
        return None
    return frozenset({(props.get("yolo:participant_id", ""), props["yolo:session_id"])})


def _csv_owners(path: Path) -> Owners | None:
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = csv.DictReader(f)
            if not {"participant", "session"} <= set(rows.fieldnames or ()):
                return None
            return frozenset((r["participant"] or "", r["session"] or "") for r in rows)
    except (OSError, UnicodeDecodeError, csv.Error):
        return None


def _boris_owners(path: Path) -> Owners | None:
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        observations = doc["observations"].values()
        return frozenset(
            (
                str(o["independent_variables"]["participant"]),
                str(o["independent_variables"]["session"]),
            )
            for o in observations
        )
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError, AttributeError):
        return None


def export_owners(path: Path) -> Owners | None:
    """The (participant, session) pairs an export holds, read from the file itself; None
    when it is not an export whose content says so (a video, a table made by hand)."""
    readers = {".eaf": _eaf_owners, ".csv": _csv_owners, ".boris": _boris_owners}
    reader = readers.get(path.suffix.lower())
    if reader is None or not _small(path):
        return None
    return reader(path)


def recorded_exports(logs: Iterable[Path]) -> list[tuple[str, Path]]:
    """(kind, path) of every export recorded beside ``logs`` (see ``record_export``)."""
    out = []
    for log in logs:
        try:
            lines = _manifest(log).read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError):
            continue
        for line in lines:
            try:
                entry = json.loads(line)
                named = Path(entry["path"])  # older records: absolute
                out.append((str(entry["kind"]), Path(os.path.normpath(log.parent / named))))
            except (ValueError, KeyError, TypeError):
                continue  # a cut-off last line
    return out


def _manifest(log: Path) -> Path:
    return log.with_name(log.stem + MANIFEST_SUFFIX)


def record_export(log: Path, kind: str, path: Path) -> None:
    """Note beside ``log`` that ``path`` was made from it, so deleting the participant can
    find it wherever it went (or say it cannot). Best effort: a read-only folder is fine."""
    manifest = _manifest(log)
    # relative to the record: a copied study folder's records name the copy's own files
    # (an absolute path would name the original's, and deleting in the copy would reach it)
    where = os.path.relpath(path.resolve(), manifest.parent.resolve())
    entry = json.dumps({"kind": kind, "path": where})
    try:
        with manifest.open("a", encoding="utf-8") as f:
            f.write(entry + "\n")
    except OSError:
        pass


@dataclass(frozen=True)
class Item:
    """A file and why it is (or is not) part of the deletion, as the user reads it."""

    path: Path
    why: str


@dataclass
class Plan:
    """What deleting a participant would do, decided from each file's content."""

    participant: str
    logs: list[Path] = field(default_factory=list)
    delete: list[Item] = field(default_factory=list)
    #: Shared files rewritten without the participant (a BIDS ``participants.tsv``).
    rewrite: list[Item] = field(default_factory=list)
    #: Files of the participant kept because they hold other children's data too, or
    #: named as the participant's but (now) someone else's: never deleted.
    kept: list[Item] = field(default_factory=list)
    #: Files that could not be read (a damaged log): whose they are is unknown.
    skipped: list[Item] = field(default_factory=list)
    #: Exports recorded as made from the participant's logs that cannot be reached.
    unreachable: list[Item] = field(default_factory=list)
    #: Shared exports (reports) made from the participant's sessions with others' (``why``
    #: is the export's kind): regenerate them.
    shared: list[Item] = field(default_factory=list)
    session_ids: list[str] = field(default_factory=list)

    @property
    def files(self) -> list[Path]:
        return [i.path for i in self.delete]


def _bids_root(path: Path) -> Path | None:
    """The dataset folder holding ``path`` (where ``participants.tsv`` is)."""
    for d in (path, *path.parents) if path.is_dir() else path.parents:
        if (d / _BIDS_PARTICIPANTS).is_file() and (d / "dataset_description.json").is_file():
            return d
    return None


def _bids_rows(tsv: Path) -> list[str]:
    try:
        with tsv.open(newline="", encoding="utf-8") as f:
            return [r.get("participant_id") or "" for r in csv.DictReader(f, delimiter="\t")]
    except (OSError, UnicodeDecodeError, csv.Error):
        return []


def _plan_bids(plan: Plan, root: Path, planned: set[Path]) -> None:
    label = f"sub-{plan.participant}"
    tsv = root / _BIDS_PARTICIPANTS
    if label in _bids_rows(tsv) and tsv not in planned:
        plan.rewrite.append(Item(tsv, f"BIDS dataset {root}: the row {label} is removed"))
        planned.add(tsv)
    sub = root / label
    if sub.is_dir():
        for p in sorted(sub.rglob("*")):
            if p.is_file() and p.resolve() not in planned:
                planned.add(p.resolve())
                plan.delete.append(Item(p.resolve(), f"BIDS dataset {root}: in {label}/"))


def plan_deletion(folder: Path, participant: str, also: Sequence[Path] = ()) -> Plan:
    """Decide, file by file from content, what deleting ``participant`` deletes or keeps.

    Each file once, as an absolute path (a relative ``--logs`` and the absolute paths the
    export records hold name the same files).
    """
    plan = Plan(participant)
    if not participant:
        return plan
    files = _files([folder, *also])
    logs = _Logs()
    for p in files:
        if p.suffix == ".jsonl":
            logs.add(p)
    for p, why in logs.unreadable.items():
        plan.skipped.append(Item(p, f"not read as a session log ({why})"))
    mine = logs.of(participant)
    recorded = recorded_exports(mine)
    for _, p in recorded:  # a log named by a record, outside the searched folders
        if p.suffix == ".jsonl" and p.is_file():
            logs.add(p)
    mine = logs.of(participant)
    plan.logs = mine
    claims = logs.claims()
    ours = {_session_of(p, logs.heads[p]) for p in mine}
    plan.session_ids = sorted(ours)
    planned: set[Path] = set()

    def delete(path: Path, why: str) -> None:
        if path not in planned:
            planned.add(path)
            plan.delete.append(Item(path, why))

    def keep(path: Path, why: str) -> None:
        if path not in planned:
            planned.add(path)
            plan.kept.append(Item(path, why))

    for log in mine:
        delete(log, f"session log: its header says participant_id {participant}")
        manifest = _manifest(log)
        if manifest.is_file():
            delete(manifest.resolve(), f"the export record of {log.name}")

    def judge(path: Path, named: bool) -> None:
        """An export: deleted only when all it holds is the participant's."""
        owners = export_owners(path)
        if owners is None:
            if named:
                keep(
                    path,
                    "recorded as an export of the participant, but its content does "
                    "not say whose it is: check it by hand",
                )
            return
        # An export made before exports carried the participant names only the session.
        theirs = {(p, s) for p, s in owners if p == participant or (not p and s in ours)}
        if not theirs:
            if named:
                whose = ", ".join(sorted({p or "(none)" for p, _ in owners})) or "nobody"
                keep(
                    path,
                    f"recorded as {participant}'s export, but it now holds {whose}'s "
                    "data (replaced since?)",
                )
            return
        others = sorted({p or "(none)" for p, _ in owners - theirs})
        if others:
            keep(path, f"holds {', '.join(others)}'s data too: regenerate it without {participant}")
            return
        disputed = sorted(s for _, s in theirs if claims.get(s, {participant}) != {participant})
        if disputed:
            keep(
                path,
                f"session {', '.join(disputed)} is also in another participant's "
                "log: check it by hand",
            )
            return
        sessions = ", ".join(sorted(s for _, s in theirs))
        delete(path, f"export holding only {participant}'s session(s) {sessions}")

    roots: set[Path] = set()
    for p in files:
        if p.suffix.lower() in _EXPORT_SUFFIXES:
            judge(p, named=False)
        elif p.name == _BIDS_PARTICIPANTS and (root := _bids_root(p)) is not None:
            roots.add(root)
    for kind, named in recorded:
        p = named.resolve() if named.exists() else named
        if kind in SHARED_KINDS and p.suffix.lower() not in _EXPORT_SUFFIXES:
            if kind == "bids-dataset" and (root := _bids_root(p)) is not None:
                roots.add(root)
            else:
                plan.shared.append(Item(p, kind))
            continue
        if not p.exists():
            if p not in planned:
                plan.unreachable.append(Item(p, f"{kind} export"))
            continue
        if kind == "bids":
            if (root := _bids_root(p)) is not None:
                roots.add(root)
        elif p.suffix == ".jsonl":
            if p in logs.heads and _participant_of(logs.heads[p]) != participant:
                keep(
                    p,
                    f"named in {participant}'s export record, but its header says "
                    f"participant {_participant_of(logs.heads[p]) or '(none)'}",
                )
        else:
            judge(p, named=True)
    if is_bids_label(participant):
        for root in sorted(roots):
            _plan_bids(plan, root, planned)
    plan.delete.sort(key=lambda i: i.path)
    return plan


def participant_files(folder: Path, participant: str, also: Sequence[Path] = ()) -> list[Path]:
    """Every file deleting ``participant`` deletes (see ``plan_deletion``)."""
    return sorted(plan_deletion(folder, participant, also).files)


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


@dataclass(frozen=True)
class Deletion:
    """What ``carry_out`` did: files deleted or rewritten, files it could not delete (why),
    and logs of the participant still found afterwards (all listed to the user)."""

    deleted: list[Path] = field(default_factory=list)
    failed: list[tuple[Path, str]] = field(default_factory=list)
    remaining: list[Path] = field(default_factory=list)
    rewritten: list[Path] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return not self.failed and not self.remaining


def _rewrite_bids_participants(tsv: Path, label: str) -> None:
    """``participants.tsv`` without ``label``'s row, replaced in one step (never half)."""
    with tsv.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f, delimiter="\t")
        columns = list(reader.fieldnames or ("participant_id",))
        rows = [r for r in reader if r.get("participant_id") != label]
    tmp = tsv.with_name(f".{tsv.name}.tmp")
    with tmp.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=columns, delimiter="\t", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, tsv)


def carry_out(plan: Plan, folder: Path, also: Sequence[Path] = ()) -> Deletion:
    """Delete and rewrite what ``plan`` says, nothing else.

    Idempotent (a file gone already is not an error, a second run deletes nothing and
    succeeds), and checked: any file that could not be deleted, and any log of the
    participant found again afterwards, is in the result rather than silently left.
    """
    participant = plan.participant
    deleted: list[Path] = []
    failed: list[tuple[Path, str]] = []
    for item in plan.delete:
        try:
            item.path.unlink()
        except FileNotFoundError:
            continue  # gone already (another run, another process): what we wanted
        except OSError as exc:
            failed.append((item.path, exc.strerror or str(exc)))
            continue
        deleted.append(item.path)
    rewritten: list[Path] = []
    for item in plan.rewrite:
        try:
            _rewrite_bids_participants(item.path, f"sub-{participant}")
        except FileNotFoundError:
            continue
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            failed.append((item.path, getattr(exc, "strerror", None) or str(exc)))
            continue
        rewritten.append(item.path)
    for f in deleted:  # a BIDS dataset's sub-<p>/ses-<id>/beh folders, once emptied
        d = f.parent
        while d.name.startswith(("sub-", "ses-", "beh")) and d.is_dir() and not any(d.iterdir()):
            d.rmdir()
            d = d.parent
    own = folder / participant
    if Path(participant).name == participant and own.is_dir() and not any(own.iterdir()):
        own.rmdir()
    failed_paths = {f for f, _ in failed}
    after = _Logs()
    for p in _files([folder, *also]):
        if p.suffix == ".jsonl":
            after.add(p)
    remaining = [p for p in after.of(participant) if p not in failed_paths]
    return Deletion(deleted, failed, remaining, rewritten)


def delete_participant(folder: Path, participant: str, also: Sequence[Path] = ()) -> Deletion:
    """Delete the participant's files (see ``plan_deletion``)."""
    return carry_out(plan_deletion(folder, participant, also), folder, also)
