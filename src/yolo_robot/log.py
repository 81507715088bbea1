"""The session log: JSON Lines, one event per line, flushed as it happens.

The field names are a stable schema that researchers' scripts rely on (docs/log-schema.md);
listeners see the same events (the CLI prints them, the web panel streams them).

Schema 2 (backwards compatible with 1: fields were only added) gives every event a
sequence number ``seq`` and its wall time ``wall`` (ISO 8601 with offset), and a behaviour
start the ``seq`` of the event that caused it (``cause``). A log is never overwritten:
when the file exists, a new name is chosen beside it.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from datetime import datetime
from pathlib import Path
from typing import IO, Any

from yolo_robot import checks
from yolo_robot.checks import (
    MAX_SESSION_SECONDS,
    Invalid,
    Problems,
    decode,
    escape,
    integer,
    parse_json,
    read_bytes,
    show,
)
from yolo_robot.errors import LogError, LogWriteError
from yolo_robot.events import EVENTS, SCHEMA_VERSION, Event, EventType, Key, Outcome
from yolo_robot.vocab import Role

__all__ = [
    "LOG_GROUP_ENV",
    "SCHEMA_VERSION",
    "SessionLog",
    "format_event",
    "json_line",
    "private_dirs",
    "read_header",
    "read_log",
    "read_logs",
    "restrict_folder",
    "restrict_mode",
    "restrict_written",
    "stamp",
    "unique_path",
    "wall_now",
]


Listener = Callable[[dict[str, Any]], None]


#: Values `_clean` leaves as they are, by exact type (a path's thousands of counts are ints).
_PLAIN: frozenset[type] = frozenset({int, str, bool, type(None)})


def _clean(value: Any) -> Any:
    """The value as JSON can hold it: NaN and infinities become null, tuples lists."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: v if type(v) in _PLAIN else _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [v if type(v) in _PLAIN else _clean(v) for v in value]
    return value


def json_line(record: dict[str, Any]) -> str:
    """One event as its log line (with the newline). UTF-8 as it is, except a record that
    holds a lone surrogate (JSON can carry ``"\\ud800"``, UTF-8 cannot): that one is written
    with ASCII escapes, so it reads back exactly as it came instead of failing to write."""
    line = json.dumps(record, ensure_ascii=False, separators=(",", ":"))
    try:
        line.encode("utf-8")
    except UnicodeEncodeError:
        line = json.dumps(record, ensure_ascii=True, separators=(",", ":"))
    return line + "\n"


def wall_now() -> str:
    """The wall time now, ISO 8601 with the local offset (what a video's clock is set to)."""
    return datetime.now().astimezone().isoformat(timespec="milliseconds")


def unique_path(path: Path) -> Path:
    """``path`` if free, else ``stem-2.ext``, ``stem-3.ext``…: a log never replaces another."""
    if not path.exists():
        return path
    n = 2
    while True:
        candidate = path.with_name(f"{path.stem}-{n}{path.suffix}")
        if not candidate.exists():
            return candidate
        n += 1


#: The group that may read session logs (the study's and the robot service's), by name;
#: unset: only the owner may (docs/study.md, docs/robot.md).
LOG_GROUP_ENV = "YOLO_ROBOT_LOG_GROUP"


def _log_gid(group: str | None) -> int | None:
    """The gid of ``group`` (or of $YOLO_ROBOT_LOG_GROUP); None: no group set."""
    name = group if group is not None else os.environ.get(LOG_GROUP_ENV, "").strip()
    if not name:
        return None
    try:
        import grp

        return grp.getgrnam(name).gr_gid
    except (ImportError, KeyError):
        raise LogWriteError(
            f"log group {show(name)} ({LOG_GROUP_ENV}) does not exist on this computer"
        ) from None


def _restrict(path: Path, fd: int | None, group: str | None, modes: tuple[int, int]) -> None:
    """``path`` (or its open ``fd``) given the log group and ``modes[1]``, or ``modes[0]``
    when no group is set."""
    gid = _log_gid(group)
    mode = modes[0] if gid is None else modes[1]
    try:
        if gid is not None:
            if fd is not None:
                os.fchown(fd, -1, gid)
            else:
                os.chown(path, -1, gid)
        if fd is not None:
            os.fchmod(fd, mode)
        else:
            os.chmod(path, mode)
    except OSError as exc:
        raise LogWriteError(
            f"cannot restrict who reads {path}: {exc.strerror or exc} (is this user in "
            f"the log group?)"
        ) from None


def restrict_mode(path: Path, fd: int | None = None, group: str | None = None) -> None:
    """Make a log readable by its owner and the log group only: 0640 and that group, or
    0600 when no group is set. Logs of children are never world-readable."""
    _restrict(path, fd, group, (0o600, 0o640))


def restrict_folder(path: Path, group: str | None = None) -> None:
    """A folder of logs or exports: 0700, or with the log group 2750 and that group (setgid,
    so files made inside get the group too: a 0640 file in a folder of the owner's group
    is unreadable to the group)."""
    _restrict(path, None, group, (0o700, 0o2750))


def private_dirs(folder: Path, group: str | None = None) -> Path:
    """``folder`` made with its missing parents, each made one restricted
    (:func:`restrict_folder`); folders that were already there are left as they are."""
    missing = []
    for p in (folder, *folder.parents):
        if p.exists():
            break
        missing.append(p)
    folder.mkdir(parents=True, exist_ok=True)
    for p in reversed(missing):
        restrict_folder(p, group)
    return folder


def restrict_written(paths: Iterable[Path], group: str | None = None) -> None:
    """Give every file just written the logs' mode (:func:`restrict_mode`): exports hold
    the same children's data as the logs they come from."""
    for path in paths:
        if path.is_file():
            restrict_mode(path, group=group)


def _fsync_dir(folder: Path) -> None:
    """Make a new directory entry durable (POSIX); a no-op where directories can't be opened."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


class SessionLog:
    """Writes events to a JSONL file (if given) and passes them to listeners.

    Each event gets ``seq`` (0, 1, 2… in writing order) and ``wall``; an event's ``cause``
    becomes the ``seq`` it was written with. ``wall_clock`` can be replaced (tests).
    """

    def __init__(
        self,
        path: str | Path | None = None,
        *,
        wall_clock: Callable[[], str] = wall_now,
        fsync: bool = False,
        group: str | None = None,
    ) -> None:
        self.path = Path(path) if path is not None else None
        #: Who else may read the log: this group (None: $YOLO_ROBOT_LOG_GROUP, if set).
        self.group = group
        #: Also ``os.fsync`` after each event, so a power cut loses at most the event being
        #: written (a flush alone leaves it in the OS cache). On by default in study mode.
        self.fsync = fsync
        self._file: IO[str] | None = None
        self.listeners: list[Listener] = []
        self.records: list[dict[str, Any]] = []
        self.keep = True
        self.wall_clock = wall_clock
        self._seq = 0
        # id(event) -> (event, seq); the event is kept so its id cannot be reused.
        self._seqs: dict[int, tuple[Event, int]] = {}

    def open(self) -> None:
        if self.path is not None and self._file is None:
            try:
                private_dirs(self.path.parent, self.group)
                # "x": refuse to open over an existing file even if one appeared just now.
                while True:
                    self.path = unique_path(self.path)
                    try:
                        # 0600 from the first byte; then the log group's mode, if one
                        fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
                    except FileExistsError:
                        continue
                    try:
                        restrict_mode(self.path, fd, self.group)
                    except LogWriteError:
                        os.close(fd)
                        self.path.unlink(missing_ok=True)
                        raise
                    self._file = os.fdopen(fd, "w", encoding="utf-8")
                    break
            except OSError as exc:
                raise LogWriteError(
                    f"cannot create the session log {self.path}: {exc.strerror or exc}"
                ) from None
            if self.fsync:
                _fsync_dir(self.path.parent)  # the new file's name must survive too

    def seq_of(self, event: Event) -> int | None:
        """The sequence number ``event`` was written with (None if it was not)."""
        entry = self._seqs.get(id(event))
        return entry[1] if entry is not None and entry[0] is event else None

    def write(self, event: Event) -> dict[str, Any]:
        body = _clean(event.to_dict())
        record: dict[str, Any] = {"seq": self._seq, "t": body.pop("t"), "wall": self.wall_clock()}
        record.update(body)
        if event.cause is not None:
            cause = self.seq_of(event.cause)
            if cause is not None:
                record["cause"] = cause
        self._seqs[id(event)] = (event, self._seq)
        self._seq += 1
        if self.keep:
            self.records.append(record)
        if self._file is not None:
            try:
                self._file.write(json_line(record))
                self._file.flush()
                if self.fsync:
                    os.fsync(self._file.fileno())
            except OSError as exc:
                self._give_up()  # later events (the safe stop's) go to listeners only
                raise LogWriteError(
                    f"cannot write the session log {self.path}: {exc.strerror or exc} "
                    f"(event {record['seq']} and later are not in the file)"
                ) from None
        for listener in list(self.listeners):
            try:
                listener(record)
            except Exception as exc:  # noqa: BLE001 - a display must never stop the robot
                # A closed terminal or pipe, a panel bug: drop that listener, keep logging.
                self.listeners.remove(listener)
                with contextlib.suppress(Exception):
                    print(
                        f"yolo-robot: a log listener failed ({type(exc).__name__}: {exc}); "
                        "it gets no more events, the session goes on",
                        file=sys.stderr,
                    )
        return record

    def _give_up(self) -> None:
        file, self._file = self._file, None
        if file is not None:
            with contextlib.suppress(OSError):
                file.close()

    def close(self) -> None:
        if self._file is not None:
            try:
                self._file.close()
            except OSError as exc:  # the last buffered bytes could not be written
                raise LogWriteError(
                    f"cannot finish the session log {self.path}: {exc.strerror or exc}"
                ) from None
            finally:
                self._file = None


#: Largest session log read (a 2-hour session at 50 Hz with every event is about 20 MiB).
MAX_LOG_BYTES = 512 * 1024 * 1024
#: Fields an event of a type must carry, and what each must be (checked on reading, so a
#: report or an export never meets an event it cannot use); then the fields checked when
#: present and not null (what a re-run, a report or an export reads). Both come from the
#: declarations in `yolo_robot.events`.
_TIME = checks.session_seconds
_SEQ = integer(0, 2**53)
#: A path's samples: milliseconds between them, sensor counts of one tick, wheel duties.
_MAX_DT_MS = int(MAX_SESSION_SECONDS * 1000)
_MAX_COUNTS = 1_000_000
_MAX_DUTY = 1000


def _checks(required: bool) -> dict[str, dict[str, Callable[[Any], Any]]]:
    out: dict[str, dict[str, Callable[[Any], Any]]] = {}
    for kind, spec in EVENTS.items():
        fields = {
            f.name: f.check for f in spec.fields if f.required is required and f.check is not None
        }
        if fields:
            out[kind.value] = fields
    return out


_REQUIRED = _checks(required=True)
_OPTIONAL = _checks(required=False)


def _whole_numbers(value: Any, key: str, lo: int, hi: int, pr: Problems) -> int | None:
    """The length of a list of whole numbers in [lo, hi] (a path has many: one pass)."""
    if not isinstance(value, list):
        pr.add(key, f"must be a list of whole numbers, got {show(value)}")
        return None
    for i, v in enumerate(value):
        if type(v) is not int or not lo <= v <= hi:
            pr.add(f"{key}[{i}]", f"must be a whole number from {lo} to {hi}, got {show(v)}")
            return None
    return len(value)


def _path_problems(record: dict[str, Any], pr: Problems) -> None:
    """A ``path`` event's arrays: whole numbers in range, one of each per sample."""
    n = _whole_numbers(record.get("dt"), "dt", 0, _MAX_DT_MS, pr)
    if record.get("source") == "touch":
        arrays = {
            k: _whole_numbers(record.get(k), k, -_MAX_COUNTS, _MAX_COUNTS, pr) for k in ("dx", "dy")
        }
    elif record.get("source") == "drive":
        wheels = record.get("wheels")
        ok = isinstance(wheels, list) and all(
            isinstance(w, list)
            and len(w) == 3
            and all(type(v) is int and -_MAX_DUTY <= v <= _MAX_DUTY for v in w)
            for w in wheels
        )
        if not ok:
            pr.add("wheels", f"must be a list of [a, b, c] duties from -{_MAX_DUTY} to {_MAX_DUTY}")
        arrays = {"wheels": len(wheels) if ok and isinstance(wheels, list) else None}
    else:
        return
    lengths = {"dt": n, **arrays}
    if None not in lengths.values() and len(set(lengths.values())) > 1:
        pr.add(
            "dt",
            "the arrays differ in length ("
            + ", ".join(f"{k} {v}" for k, v in lengths.items())
            + "): one of each per sample",
        )


def _event_problems(record: Any) -> list[str]:
    if not isinstance(record, dict):
        return [f"expected a JSON object (one event), got {show(record)}"]
    pr = Problems()
    kind = record.get("type")
    if not isinstance(kind, str):
        pr.add(
            "type",
            "missing: not a session event"
            if kind is None
            else f"must be a string, got {show(kind)}",
        )
    if "t" not in record:
        pr.add("t", "missing (the session time of the event)")
    else:
        pr.value(record["t"], "t", _TIME, 0.0)
    for key in ("seq", "cause"):  # optional, but a number when there
        if key in record:
            pr.value(record[key], key, _SEQ, 0)
    if not isinstance(kind, str):
        return pr.items
    for key, parse in _REQUIRED.get(kind, {}).items():
        if key not in record:
            pr.add(key, f"missing (a {kind} event has it)")
        else:
            pr.value(record[key], key, parse, None)
    for key, parse in _OPTIONAL.get(kind, {}).items():
        if record.get(key) is not None:
            pr.value(record[key], key, parse, None)
    if kind == EventType.PATH:
        _path_problems(record, pr)
    return pr.items


def read_log(path: str | Path) -> Iterator[dict[str, Any]]:
    """Events of a log file, each checked; a truncated last line (a crash mid-write) is
    skipped, anything else wrong is a `LogError` naming the file and the line.

    The whole file is checked before the first event is given, so a report or an export
    never writes half a result from a damaged log.
    """
    name = str(path)
    try:
        data = read_bytes(path, MAX_LOG_BYTES)
    except Invalid as exc:
        raise LogError(name, [str(exc)]) from None
    lines = data.split(b"\n")
    # The last line with content may be cut short by a crash: that one alone is skipped.
    last = max((i for i, line in enumerate(lines) if line.strip()), default=-1)
    records: list[dict[str, Any]] = []
    pr = Problems()
    cut_short = 0  # the line number of a skipped cut-short last line, if any
    first = True
    header = 0  # the line of the session_start
    last_seq: tuple[int, int] | None = None  # (seq, line) of the last event with a seq
    for i, raw in enumerate(lines):
        if not raw.strip():
            continue
        at = f"line {i + 1}"
        was_first, first = first, False
        try:
            record = parse_json(decode(raw))
        except Invalid as exc:
            # Cut short while being written: the start of one of our lines ({"seq":…).
            if i == last and raw.lstrip().startswith(b"{") and not raw.rstrip().endswith(b"}"):
                cut_short = i + 1
                break
            pr.add(at, str(exc))
            continue
        found = _event_problems(record)
        if found:
            for problem in found:
                pr.add(at, problem)
            continue
        kind, seq = record["type"], record.get("seq")
        if kind == EventType.SESSION_START:
            if header:
                pr.add(
                    at,
                    f"a second session_start (the header is line {header}): a log "
                    "holds one session",
                )
            header = i + 1
        elif was_first:
            pr.add(
                at,
                f"the first event is {show(kind)}: a log begins with its "
                "session_start header (missing)",
            )
        if seq is not None:
            if last_seq is not None and seq <= last_seq[0]:
                how = "repeats" if seq == last_seq[0] else "goes back"
                pr.add(
                    at,
                    f"seq {seq} {how} (line {last_seq[1]} has seq {last_seq[0]}): "
                    "each event's seq is greater than the one before",
                )
            last_seq = (seq, i + 1)
        records.append(record)
    if pr and not records:
        pr.items.insert(0, "no session events (is this a session log?)")
    elif not pr and not records and cut_short:
        pr.add(
            f"line {cut_short}",
            "no session events: its only line is not a whole JSON event (cut short?)",
        )
    elif not pr and not records:
        pr.add("", "no session events in the file (it is empty)")
    pr.raise_for(LogError, name, limit=20)
    return iter(records)


def stamp(t: float) -> str:
    """A session time as the terminal shows it: ``01:02.500``."""
    return f"{int(t // 60):02d}:{t % 60:06.3f}"


def read_logs(
    paths: Iterable[str | Path], skipped: Callable[[LogError], None]
) -> list[tuple[Path, list[dict[str, Any]]]]:
    """Several logs for a command that can work on the rest: a log ``read_log`` refuses is
    left out and handed to ``skipped`` (which says so, with the file, line and rule), and so
    is a second copy of a session already read (it would count twice); when none can be
    read, the first refusal is raised."""
    out: list[tuple[Path, list[dict[str, Any]]]] = []
    errors: list[LogError] = []
    seen: dict[str, Path] = {}
    for p in paths:
        try:
            records = list(read_log(p))
        except LogError as exc:
            errors.append(exc)
            continue
        session_id = records[0].get("session_id") if records else None
        if isinstance(session_id, str) and session_id in seen:
            errors.append(
                LogError(
                    str(p),
                    [f"the same session ({session_id}) as {seen[session_id]}: a copy counts once"],
                )
            )
            continue
        if isinstance(session_id, str):
            seen[session_id] = Path(p)
        out.append((Path(p), records))
    if errors and not out:
        raise errors[0]
    for error in errors:
        skipped(error)
    return out


#: Largest header line read by ``read_header`` (the character and scenario TOML are in it).
MAX_HEADER_BYTES = 16 * 1024 * 1024


def read_header(path: str | Path) -> dict[str, Any]:
    """The ``session_start`` of a log, checked like ``read_log`` checks it, without reading
    the rest: whose session a file is (deleting a participant) even when a later line is
    damaged. A `LogError` says why a file is not a session log."""
    name = str(path)
    try:
        with Path(path).open("rb") as f:
            raw = f.readline(MAX_HEADER_BYTES + 1)
    except OSError as exc:
        raise LogError(name, [f"cannot read file: {exc.strerror or exc}"]) from None
    if len(raw) > MAX_HEADER_BYTES:
        raise LogError(name, ["line 1: longer than the largest header a log has"])
    try:
        record = parse_json(decode(raw))
    except Invalid as exc:
        raise LogError(name, [f"line 1: {exc}"]) from None
    problems = _event_problems(record)
    if not problems and record.get("type") != EventType.SESSION_START:
        problems = ["not a session_start: a session log begins with its header"]
    if problems:
        raise LogError(name, [f"line 1: {p}" for p in problems])
    return dict(record)


#: A list field longer than this shows its first items and its length: a path's hundreds
#: of numbers are the log's to keep, not a line's to show.
SHOWN_ITEMS = 4


def _short(value: Any) -> Any:
    if isinstance(value, list) and len(value) > SHOWN_ITEMS:
        head = ", ".join(str(v) for v in value[:SHOWN_ITEMS])
        return f"[{head}, … {len(value)} values]"
    return value


def format_event(r: dict[str, Any]) -> str:
    """One event as a line a researcher reads while the session runs (every field)."""
    kind = r.get("type", "?")
    if kind == EventType.BEHAVIOR_START:
        extra = ""
        if r.get(Key.ROLE) == Role.CREATIVITY:
            extra = f" ({r.get('technique')} of {r.get('shape')} → {r.get('answered_with')})"
        text = f"▶ {r.get('role')}: {r.get('name')}{extra}"
    elif kind == EventType.BEHAVIOR_END:
        text = f"■ {r.get('role')}: {r.get('name')} {r.get('outcome')}"
    elif kind == EventType.TOUCH_START:
        text = "✋ touch"
    elif kind == EventType.TOUCH_END:
        text = f"✋ release after {r.get('duration', 0):.2f} s"
    elif kind == EventType.SHAPE:
        text = f"◆ shape {r.get('shape')} ({r.get('confidence', 0):.2f}, {r.get('window')})"
    elif kind == EventType.PHASE:
        text = f"— phase {r.get('phase')} —"
    elif kind == EventType.SESSION_START:
        text = (
            f"session start: {r.get('character')} ({r.get('character_source')}), seed "
            f"{r.get('seed')}, {r.get('clock')} clock at {r.get('rate')} Hz, body {r.get('body')}"
        )
    elif kind == EventType.SESSION_END:
        text = f"session end: {r.get('reason')}"
    elif kind == EventType.STORY_END:
        text = "— the story ends —"
    elif kind == EventType.SYNC:
        flashes = r.get("flashes") or []
        text = f"✦ sync flashes ({r.get('which')}): {len(flashes)}"
    else:
        skip = {"t", "type", "seq", "wall"}
        text = kind + " " + " ".join(f"{k}={_short(v)}" for k, v in r.items() if k not in skip)
    # Names and descriptions come from files: escaped, they cannot forge a line.
    return f"{stamp(r.get('t', 0.0))}  {escape(text)}"


class EventPrinter:
    """Prints events readably, folding the idle behaviour's endless restarts into one line.

    The log keeps every event; a person watching only needs to know the robot is idling.
    ``line`` makes each event's line (``format_event``: every field); an event it gives
    ``None`` for is not printed.
    """

    def __init__(
        self,
        write: Callable[[str], None],
        line: Callable[[dict[str, Any]], str | None] = format_event,
    ) -> None:
        self.write = write
        self.line = line
        self._held: dict[str, Any] | None = None

    def _print(self, r: dict[str, Any]) -> None:
        text = self.line(r)
        if text is not None:
            self.write(text)

    def __call__(self, r: dict[str, Any]) -> None:
        held, self._held = self._held, None
        if held is not None:
            restart = (
                r.get("type") == EventType.BEHAVIOR_START
                and r.get(Key.ROLE) == Role.IDLE
                and r.get("t") == held.get("t")
            )
            if restart:
                return
            self._print(held)
        idle_done = r.get(Key.ROLE) == Role.IDLE and r.get(Key.OUTCOME) == Outcome.COMPLETED
        if r.get("type") == EventType.BEHAVIOR_END and idle_done:
            self._held = r
            return
        self._print(r)
