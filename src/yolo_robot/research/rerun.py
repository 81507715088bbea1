"""Re-run a session from its log, and compare the events.

The header keeps everything a session depends on: the character as played (canonical
TOML, checked against its SHA-256), the seed, control rate, time limit, sync pattern and
the shape model (found again by its hash: the shipped default, the file the header names,
or one given). A simulated session's child is its scenario (text and hash in the header);
any other session's child — on the robot, or a person in the web panel — is replayed from
the log itself: its touches (``touch_start``/``touch_end``), the sensor counts of each
touch (``path`` events) and the robot's faults, fed tick by tick to the same planner. The
re-run uses virtual time; what can differ after a real clock's late ticks is in
docs/study.md.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from yolo_robot.body.base import Fault, OpticalSensor, TouchSensor
from yolo_robot.body.fake import FakeBody
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.clock import VirtualClock
from yolo_robot.errors import RerunError
from yolo_robot.events import FAULT_TYPES, EndReason, EventType
from yolo_robot.log import read_log
from yolo_robot.provenance import text_sha256
from yolo_robot.scenario import scenario_from_text
from yolo_robot.vocab import RecognitionMode

__all__ = [
    "LoggedChildBody",
    "RerunError",
    "RerunResult",
    "compare_records",
    "rerun_log",
    "session_from_header",
]

#: Fields that differ between any two runs (when, not what).
VOLATILE = frozenset({"wall", "started_at"})
#: The fields every event has (the rest of a fault event is its detail).
_EVENT_KEYS = frozenset({"seq", "t", "wall", "type", "cause"})
_PATH = ("dt", "dx", "dy")
#: Header fields of the machine a session ran on: a re-run elsewhere differs there.
_MACHINE = ("versions", "software", "os", "git", "body_info")
#: Header fields the Session itself writes (the rest came from the app as metadata).
_SESSION_FIELDS = frozenset(
    {
        "seq",
        "t",
        "wall",
        "type",
        "schema_version",
        "session_id",
        "started_at",
        "software",
        "character",
        "character_source",
        "character_toml",
        "character_sha256",
        "character_toml_error",
        "seed",
        "clock",
        "rate",
        "max_seconds",
        "body",
        "shapes_model",
        "sync_flashes",
        "versions",
        "os",
        "git",
        "body_info",
        "recognition",
    }
)


def _ints(value: Any) -> list[int]:
    """A path event's list of counts or ms (nothing, if it is not one: an odd log)."""
    if not isinstance(value, list):
        return []
    return [int(v) for v in value if isinstance(v, int | float) and not isinstance(v, bool)]


class _NamedVirtualClock(VirtualClock):
    """Virtual time under the recorded clock's name (the header compares equal), that can
    ask for the stop the logged session had (``stop_after``)."""

    def __init__(self, name: str = "virtual") -> None:
        super().__init__()
        self.name = name
        #: (t, stop): call ``stop`` when a tick after ``t`` is waited for (t < 0: the first).
        self.stop_after: tuple[float, Callable[[], None]] | None = None

    def wait_until(self, t: float) -> float:
        if self.stop_after is not None and t > self.stop_after[0] + 1e-9:
            self.stop_after[1]()
            self.stop_after = None
        return super().wait_until(t)


#: How a session ends by itself; any other end (a signal, Ctrl-C, the panel's stop, a
#: driver error's stop) came from outside, and the re-run is stopped at the same tick.
_OWN_ENDS = (EndReason.STORY_END, EndReason.TIME_LIMIT)


def _stop_as_logged(session: Any, logged: Sequence[dict[str, Any]]) -> str | None:
    """Make the re-run stop where the logged session was stopped (same time, same
    reason); the reason, or None for a session that ended by itself."""
    end = logged[-1] if logged and logged[-1].get("type") == EventType.SESSION_END else None
    reason = str(end.get("reason") or "") if end is not None else ""
    if end is None or reason in _OWN_ENDS or reason.startswith(EndReason.ERROR):
        return None
    clock = session.clock
    assert isinstance(clock, _NamedVirtualClock)
    t = float(end.get("t") or 0.0) if int(end.get("ticks") or 0) > 0 else -1.0
    clock.stop_after = (t, lambda: session.request_stop(reason))
    return reason


class _LoggedTouch(TouchSensor):
    def __init__(self, spans: list[tuple[float, float]]) -> None:
        self.spans = spans
        self.now = 0.0

    def is_touched(self) -> bool:
        return any(a - 1e-9 <= self.now < b - 1e-9 for a, b in self.spans)


class _LoggedOptical(OpticalSensor):
    def __init__(self, counts: dict[int, tuple[int, int]]) -> None:
        self.counts = counts
        self.now = 0.0

    def read_motion(self) -> tuple[int, int]:
        return self.counts.get(round(self.now * 1000), (0, 0))


class LoggedChildBody(FakeBody):
    """A body whose child is the log: touched between each ``touch_start`` and its
    ``touch_end``, the sensor counts of each touch's ``path`` event at their ticks, the
    logged faults again at their ticks; wheels and lights recorded, as a fake's."""

    def __init__(self, records: Sequence[dict[str, Any]], name: str) -> None:
        spans: list[tuple[float, float]] = []
        counts: dict[int, tuple[int, int]] = {}
        self._faults_at: dict[int, list[Fault]] = {}
        start: float | None = None
        for r in records:
            kind, t = r.get("type"), float(r.get("t") or 0.0)
            if kind == EventType.TOUCH_START:
                start = t
            elif kind == EventType.TOUCH_END and start is not None:
                spans.append((start, t))
                start = None
            elif kind == EventType.PATH and r.get("source") == "touch":
                ms = round(float(r.get("t0") or 0.0) * 1000)
                dts, dxs, dys = (_ints(r.get(k)) for k in _PATH)
                for dt, dx, dy in zip(dts, dxs, dys, strict=False):
                    ms += int(dt)
                    counts[ms] = (int(dx), int(dy))
            elif kind in FAULT_TYPES:
                detail = {k: v for k, v in r.items() if k not in _EVENT_KEYS}
                device = str(detail.pop("device", ""))
                fault = Fault(str(kind), device, detail)
                self._faults_at.setdefault(round(t * 1000), []).append(fault)
        if start is not None:
            spans.append((start, float("inf")))  # still held when the log ends
        self.touches = len(spans)
        self.faults = sum(len(f) for f in self._faults_at.values())
        super().__init__(touch=_LoggedTouch(spans), optical=_LoggedOptical(counts), name=name)  # type: ignore[arg-type]

    def advance(self, now: float) -> None:
        super().advance(now)
        self.touch.now = self.optical.now = now  # type: ignore[attr-defined]

    def take_faults(self) -> list[Fault]:
        return self._faults_at.pop(round(self.now * 1000), [])


@dataclass
class RerunResult:
    """How the re-run compares with the log."""

    compared: int
    differences: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    records: list[dict[str, Any]] = field(default_factory=list)

    @property
    def same(self) -> bool:
        return not self.differences


def _strip(r: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in r.items() if k not in VOLATILE}


def compare_records(
    logged: Sequence[dict[str, Any]], rerun: Sequence[dict[str, Any]], limit: int = 5
) -> list[str]:
    """The first ``limit`` differences (by sequence) beyond the volatile fields."""
    out: list[str] = []
    for i, (a, b) in enumerate(zip(logged, rerun, strict=False)):
        a2, b2 = _strip(a), _strip(b)
        if a.get("type") == EventType.SESSION_START:
            for key in _MACHINE:  # where and with what it ran, not what it did
                a2.pop(key, None), b2.pop(key, None)
        if a2 != b2:
            keys = sorted(k for k in set(a2) | set(b2) if a2.get(k) != b2.get(k))
            was, now = [a2.get(k) for k in keys], [b2.get(k) for k in keys]
            out.append(
                f"event {i} ({a.get('type')} at t={a.get('t')}): differs in {', '.join(keys)}"
                f" (log {str(was)[:200]}, re-run {str(now)[:200]})"
            )
            if len(out) >= limit:
                return out
    if len(logged) != len(rerun):
        out.append(f"the log has {len(logged)} events, the re-run {len(rerun)}")
    return out


def _recognizer(spec: dict[str, Any] | None, given: Any, model: Path | None) -> Any:
    if given is not None:
        return given
    if spec is None:
        return None
    want = spec.get("sha256")
    cls = str(spec.get("class", ""))
    if not want:
        raise RerunError(
            f"the session used recogniser {cls or '?'} with no model hash; "
            "give the same recogniser (rerun_log(..., recognizer=...))"
        )
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.shapes.model import SHIPPED_MODELS

    candidates: list[Path | str | None] = [model] if model is not None else []
    name = str(spec.get("name") or "")
    if not candidates:
        shipped = name in SHIPPED_MODELS or name.startswith("default:")
        candidates = [name] if shipped else [Path(name)] if name else []
    for c in candidates:
        if isinstance(c, Path) and not c.exists():
            continue
        r = load_recognizer(c)
        if r.model_sha256 == want:
            allowed = spec.get("allowed")
            if allowed:
                from yolo_robot.vocab import Shape

                r = r.restricted([Shape.parse(a) for a in allowed])
            return r
    raise RerunError(
        f"the shape model {name or '?'} (sha256 {want}) is not here "
        "(or its file changed): pass the same model with --shapes-model FILE"
    )


def session_from_header(
    header: dict[str, Any],
    *,
    recognizer: Any = None,
    shapes_model: Path | None = None,
    records: Sequence[dict[str, Any]] | None = None,
) -> Any:
    """A Session that repeats the logged one (not run yet; its log is kept in memory);
    a session without a scenario needs the log's ``records`` (its child's inputs)."""
    from yolo_robot.behaviors.sync import SyncFlash
    from yolo_robot.characters.loader import load_character_text
    from yolo_robot.launch import SessionSpec, build_session

    missing = [
        k
        for k in ("character_toml", "character_sha256", "scenario_toml", "seed", "rate")
        if header.get(k) is None
    ]
    replayed = header.get("scenario_toml") is None or header.get("body") not in (None, "sim")
    if replayed:
        missing = [k for k in missing if k != "scenario_toml"]
        if records is None:
            raise RerunError("a session without a scenario re-runs from its log's events")
    if missing:
        raise RerunError(
            "the log's header lacks "
            + ", ".join(missing)
            + " (a log of an older version, or a session with no scenario): cannot re-run it"
        )
    text = str(header["character_toml"])
    if text_sha256(text) != header["character_sha256"]:
        raise RerunError("character_toml does not match character_sha256: the log was edited")
    character = load_character_text(text, str(header.get("character_source") or "<log>"))
    seed = int(header["seed"])
    body: Any
    # virtual time under the recorded clock's name (a --realtime or robot session's "real")
    clock = _NamedVirtualClock(str(header.get("clock") or "virtual"))
    if replayed:
        assert records is not None
        body = LoggedChildBody(records, str(header.get("body") or "replay"))
    else:
        scenario_text = str(header["scenario_toml"])
        if header.get("scenario_sha256") not in (None, text_sha256(scenario_text)):
            raise RerunError("scenario_toml does not match scenario_sha256: the log was edited")
        source = str(header.get("scenario_source") or "<log>")
        scenario = scenario_from_text(scenario_text, source)
        body = SimBody(SimWorld(scenario.child_actions(random.Random(seed))))
    flashes = header.get("sync_flashes")
    metadata = {k: v for k, v in header.items() if k not in _SESSION_FIELDS}
    recognition = header.get("recognition")  # how shapes were recognised
    return build_session(
        SessionSpec(
            character,
            body=body,
            clock=clock,
            recognizer=_recognizer(header.get("shapes_model"), recognizer, shapes_model),
            seed=seed,
            rate=float(header["rate"]),
            log=None,  # kept in memory
            max_seconds=header.get("max_seconds"),
            metadata=metadata,
            session_id=str(header.get("session_id") or "") or None,
            sync=SyncFlash([(float(a), float(b)) for a, b in flashes]) if flashes else None,
            recognition=None if recognition is None else RecognitionMode.parse(recognition),
        )
    )


def rerun_log(
    path: Path,
    *,
    recognizer: Any = None,
    shapes_model: Path | None = None,
) -> RerunResult:
    """Re-run the session of ``path`` from its header; compare every event with the log."""
    logged = list(read_log(path))
    if not logged or logged[0].get("type") != EventType.SESSION_START:
        raise RerunError(f"{path}: no session_start header")
    header = logged[0]
    session = session_from_header(
        header, recognizer=recognizer, shapes_model=shapes_model, records=logged
    )
    notes = []
    if isinstance(session.body, LoggedChildBody):
        notes.append(
            f"the child replayed from the log: {session.body.touches} touch(es), "
            f"{session.body.faults} fault(s)"
        )
    if header.get("clock") not in (None, "virtual"):
        notes.append(
            f"recorded on the {header.get('clock')} clock: ticks skipped after a late tick "
            "are run here, so events can differ there (docs/study.md)"
        )
    stopped = _stop_as_logged(session, logged)
    if stopped is not None:
        notes.append(f"stopped early ({stopped}): the re-run stops at the same tick")
    session.run()
    records = session.log.records
    from yolo_robot import __version__

    version = (header.get("versions") or {}).get("yolo_robot")
    if version != __version__:
        notes.append(f"recorded with yolo-robot {version}, re-run with {__version__}")
    diffs = compare_records(logged, records)
    return RerunResult(min(len(logged), len(records)), diffs, notes, records)
