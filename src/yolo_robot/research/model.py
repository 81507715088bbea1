"""A session log read back as intervals on tiers: the common ground of every export.

Each tier is what a video coder would annotate: the robot's behaviours (with role and,
for creativity, technique), the child's touches, recognised shapes, story phases and sync
flashes. Times stay in session seconds here; ``VideoSync`` maps them to video time.
Logs of schema 1 (no ``seq``/``cause``) are read too; a log cut short (a crash) is read
up to its last whole event, and what was still open is closed at the last time seen.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path
from typing import Any

from yolo_robot.errors import ExportError
from yolo_robot.events import FAULT_TYPES, EventType, Key, Trigger
from yolo_robot.log import read_log
from yolo_robot.vocab import Role, Technique

__all__ = [
    "FAULT_INSTANTS",
    "RESPONSE_KEYS",
    "RESPONSE_ROLES",
    "TIERS",
    "Interval",
    "SessionData",
    "Tier",
    "VideoSync",
    "load_session",
    "session_from_records",
]


class Tier(StrEnum):
    """The annotation tiers, in display order (those named after an event type spell it)."""

    PHASE = EventType.PHASE.value
    BEHAVIOR = "behaviour"  # the tier's name in exports (ELAN, BORIS) keeps its spelling
    TOUCH = "touch"
    SHAPE = EventType.SHAPE.value
    SYNC = EventType.SYNC.value
    FAULT = "fault"


#: Tier names, in display order.
TIERS: tuple[str, ...] = tuple(Tier)
#: Roles that answer a touch (spec §5 rule 5).
RESPONSE_ROLES: tuple[str, ...] = (Role.SOCIAL, Role.CREATIVITY)
#: How a response is counted: a social move, or a creativity answer by its technique.
RESPONSE_KEYS: tuple[str, ...] = (
    Role.SOCIAL,
    *(f"{Role.CREATIVITY}/{t}" for t in (Technique.MIRROR, Technique.CONTRAST)),
)
#: Values of the ``fault`` tier's instants (a lost sensor is a span, ``sensor lost``).
FAULT_INSTANTS: tuple[str, ...] = (
    "reports dropped",
    "late ticks",
    "tick stall",
    "lights error",
    "wheels error",
    "touch error",
    "optical error",
    "device error",
)
#: Clock drift between camera and robot beyond which ``--sync-marks`` warns (0.5 %: clocks
#: drift by parts per million; a larger scale means a wrong mark).
MAX_CLOCK_DRIFT = 0.005
#: The planner's recognition window (seconds), for logs that do not say where one began.
_WINDOW_SECONDS = 3.0


@dataclass(frozen=True)
class Interval:
    """One annotation: a tier, an onset and duration (session seconds) and a value."""

    tier: str
    onset: float
    duration: float
    value: str
    role: str = ""
    technique: str = ""
    phase: str = ""
    detail: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def end(self) -> float:
        return self.onset + self.duration


@dataclass(frozen=True)
class VideoSync:
    """Session time → video time: ``video = offset + scale · t`` (scale ≠ 1 is drift)."""

    offset: float = 0.0
    scale: float = 1.0

    def __call__(self, t: float) -> float:
        return self.offset + self.scale * t

    def sees(self, iv: Interval) -> bool:
        """Is ``iv`` in the video? Not when it ended before the video started (a negative
        offset): ELAN and BORIS leave it out (``export`` warns how many) rather than
        squash it to the first milliseconds; one still going on at video time 0 starts
        there."""
        if iv.duration <= 0:
            return self(iv.onset) >= 0
        return self(iv.end) > 0

    @classmethod
    def from_marks(
        cls,
        session: SessionData,
        video_start: float,
        video_end: float,
        *,
        video_length: float | None = None,
        warn: Callable[[str], None] | None = None,
    ) -> VideoSync:
        """Offset and drift from the video times of the first flash of each sync pattern;
        refused when negative or after the video's end (``video_length``, when known),
        ``warn`` told when the implied drift is beyond ``MAX_CLOCK_DRIFT``."""
        starts = [iv.onset for iv in session.tier(Tier.SYNC) if iv.detail.get("flash") == 1]
        where = session.path if session.path is not None else "session"
        if len(starts) < 2 or starts[-1] <= starts[0]:
            raise ExportError(
                f"{where}: --sync-marks needs a start and an end sync pattern in the log "
                f"(found {len(starts)}; a log cut short has no end pattern): use --offset"
            )
        if video_start < 0 or video_end < 0:
            raise ExportError(
                f"{where}: --sync-marks {video_start:g} {video_end:g}: a video time cannot be "
                "negative"
            )
        if video_end <= video_start:
            raise ExportError(f"{where}: --sync-marks: the end mark must come after the start")
        if video_length is not None and max(video_start, video_end) > video_length:
            raise ExportError(
                f"{where}: --sync-marks {video_start:g} {video_end:g}: after the end of the "
                f"video ({video_length:g} s long)"
            )
        t0, t1 = starts[0], starts[-1]
        scale = (video_end - video_start) / (t1 - t0)
        if abs(scale - 1.0) > MAX_CLOCK_DRIFT and warn is not None:
            warn(
                f"{where}: --sync-marks {video_start:g} {video_end:g} imply a clock scale of "
                f"{scale:.4f} ({(scale - 1) * 100:+.2f} %), beyond ±{MAX_CLOCK_DRIFT:.1%}: "
                "a camera and a robot drift far less; check the marks are the first flash of "
                "each pattern"
            )
        return cls(video_start - scale * t0, scale)


@dataclass
class SessionData:
    """One session: its header, its raw events and the intervals derived from them."""

    path: Path | None
    header: dict[str, Any]
    records: list[dict[str, Any]]
    intervals: list[Interval]
    end_time: float
    end_reason: str

    @property
    def participant(self) -> str:
        return str(self.header.get("participant_id") or "")

    @property
    def session_id(self) -> str:
        sid = self.header.get("session_id")
        if sid:
            return str(sid)
        return self.path.stem if self.path is not None else ""

    @property
    def condition(self) -> str:
        return str(self.header.get("condition") or "")

    @property
    def setup(self) -> dict[str, str]:
        """What every export row or file carries about the session's set-up (text)."""
        h = self.header
        seed = h.get("seed")
        return {
            "participant": self.participant,
            "session": self.session_id,
            "condition": self.condition,
            "experimenter": str(h.get("experimenter") or ""),
            "character": str(h.get("character") or ""),
            "character_sha256": str(h.get("character_sha256") or ""),
            "seed": "" if seed is None else str(seed),
            "scenario": str(h.get("scenario") or ""),
            "software": str(h.get("software") or ""),
            # the child's, from the study metadata (docs/study.md)
            "age": str(h.get("age_years") if h.get("age_years") is not None else "")
            or str(h.get("age_band") or ""),
            "assent": str(h.get("assent") or ""),
            "guardian_consent": str(h.get("guardian_consent") or ""),
        }

    def tier(self, name: str) -> list[Interval]:
        return [iv for iv in self.intervals if iv.tier == name]


def load_session(path: str | Path) -> SessionData:
    """Read a log file (tolerating a truncated last line) into a ``SessionData``."""
    p = Path(path)
    return session_from_records(list(read_log(p)), p)


def _num(value: Any, default: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return default
    return float(value)


def session_from_records(
    records: Sequence[dict[str, Any]], path: Path | None = None
) -> SessionData:
    """Derive the tiers from events, in the order they were logged."""
    header: dict[str, Any] = {}
    for r in records:
        if r.get("type") == EventType.SESSION_START:
            header = dict(r)
            break
    by_seq = {r["seq"]: r for r in records if isinstance(r.get("seq"), int)}
    end_time = max((_num(r.get("t")) for r in records), default=0.0)
    end_reason = "truncated"
    out: list[Interval] = []
    phase = "none"
    phase_start = 0.0
    touch_start: float | None = None
    last_touch_end: dict[str, Any] | None = None
    open_runs: dict[Any, tuple[dict[str, Any], str, float | None, dict[str, Any] | None]] = {}
    last_shape: dict[str, Any] | None = None
    lost: dict[str, tuple[float, dict[str, Any]]] = {}  # device -> (since, its event)
    for r in records:
        kind = r.get("type")
        t = _num(r.get("t"))
        if kind == EventType.PHASE:
            if phase != "none":
                out.append(Interval(Tier.PHASE.value, phase_start, t - phase_start, phase))
            phase, phase_start = str(r.get("phase")), t
        elif kind == EventType.STORY_END:
            if phase != "none":
                out.append(Interval(Tier.PHASE.value, phase_start, t - phase_start, phase))
            phase = "none"
        elif kind == EventType.TOUCH_START:
            touch_start = t
        elif kind == EventType.TOUCH_END:
            start = touch_start if touch_start is not None else t - _num(r.get("duration"))
            out.append(Interval(Tier.TOUCH.value, start, t - start, "touch"))
            touch_start = None
            last_touch_end = r
        elif kind == EventType.SHAPE:
            if r.get("provisional") or r.get("shape") == "none":
                continue  # not an answer: the final gesture's interval covers the touch
            last_shape = r
            since = _num(r.get("start", r.get("window_start")), -1.0)
            if since < 0:
                since = t - _WINDOW_SECONDS
                if touch_start is not None:
                    since = max(since, touch_start)
            until = _num(r.get("window_end", r.get("end")), t)
            out.append(
                Interval(
                    Tier.SHAPE.value,
                    since,
                    max(until - since, 0.0),
                    str(r.get("shape")),
                    phase="" if phase == "none" else phase,
                    detail={
                        Key.CONFIDENCE.value: r.get(Key.CONFIDENCE),
                        "window": r.get("window"),
                        "seq": r.get("seq"),
                    },
                )
            )
        elif kind == EventType.SYNC:
            for i, pair in enumerate(r.get("flashes") or [], start=1):
                on, off = _num(pair[0]), _num(pair[1])
                out.append(
                    Interval(
                        Tier.SYNC.value,
                        on,
                        off - on,
                        f"{r.get('which')} flash {i}",
                        detail={"which": r.get("which"), "flash": i},
                    )
                )
        elif kind == EventType.BEHAVIOR_START:
            latency: float | None = None
            cause = by_seq.get(r.get("cause")) if "cause" in r else None
            if cause is None and "cause" not in r and r.get(Key.TRIGGER) == Trigger.TOUCH_END:
                cause = last_touch_end  # schema 1: the latest release is the cause
            answered: dict[str, Any] | None = None
            if cause is not None and cause.get("type") == EventType.SHAPE:
                # a creativity answers a shape; the latency runs from the release before it
                answered = cause
                cause = by_seq.get(cause.get("cause")) or last_touch_end
            elif r.get(Key.ROLE) == Role.CREATIVITY and last_shape is not None:
                answered = last_shape  # older logs: the planner answers the latest shape
            answers_touch = r.get("role") in RESPONSE_ROLES  # not attention, idle, goodbye…
            if answers_touch and cause is not None and cause.get("type") == EventType.TOUCH_END:
                latency = round(t - _num(cause.get("t")), 6)
            if answered is not None and str(answered.get("shape")) != str(r.get("shape")):
                answered = None  # not the shape this response names: do not guess
            run_phase = str(r.get("phase") or phase)
            open_runs[r.get("id")] = (
                r,
                "" if run_phase == "none" else run_phase,
                latency,
                answered,
            )
        elif kind == EventType.BEHAVIOR_END:
            run = open_runs.pop(r.get("id"), None)
            if run is not None and run[0].get(Key.ROLE) != Role.SYNC:  # flashes are the sync tier
                out.append(_behavior(run, t, str(r.get("outcome"))))
        elif kind == EventType.SESSION_END:
            end_reason = str(r.get("reason"))
        elif kind in FAULT_TYPES:
            fault = _fault(r, t, lost)
            if fault is not None:
                out.append(fault)
    for device, (since, r) in lost.items():  # still lost when the log ends
        out.append(_lost_span(since, end_time, r, device))
    for run in open_runs.values():
        if run[0].get(Key.ROLE) != Role.SYNC:
            out.append(_behavior(run, end_time, "unfinished"))
    if touch_start is not None:
        out.append(Interval(Tier.TOUCH.value, touch_start, end_time - touch_start, "touch"))
    if phase != "none":
        out.append(Interval(Tier.PHASE.value, phase_start, end_time - phase_start, phase))
    out = _with_phases(out)
    out.sort(key=lambda iv: (TIERS.index(iv.tier) if iv.tier in TIERS else 99, iv.onset))
    return SessionData(path, header, list(records), out, end_time, end_reason)


def _lost_span(since: float, until: float, r: dict[str, Any], device: str) -> Interval:
    detail = {"kind": EventType.SENSOR_LOST.value, "device": device, "reason": r.get("reason")}
    text = f"{device} sensor lost ({r.get('reason') or 'unplugged'})"
    return Interval(
        Tier.FAULT.value,
        since,
        max(until - since, 0.0),
        "sensor lost",
        detail=detail | {"text": text},
    )


def _fault(
    r: dict[str, Any], t: float, lost: dict[str, tuple[float, dict[str, Any]]]
) -> Interval | None:
    """A fault event as an interval of the ``fault`` tier: a lost sensor spans until it is
    back (``lost`` holds the open ones); the others are instants (duration 0)."""
    kind = str(r.get("type"))
    device = str(r.get("device") or "")
    if kind == EventType.SENSOR_LOST:
        lost.setdefault(device, (t, r))
        return None
    if kind == EventType.SENSOR_BACK:
        opened = lost.pop(device, None)
        return None if opened is None else _lost_span(opened[0], t, opened[1], device)
    if kind == EventType.SENSOR_DROPPED:
        value, text = "reports dropped", f"{device}: {r.get('count')} report(s) dropped"
    elif kind == EventType.LATE_TICKS:
        value = "tick stall" if r.get("stall") else "late ticks"
        text = f"{r.get('count')} tick(s) late, worst {r.get('late_ms')} ms"
    else:
        value = f"{device} error" if f"{device} error" in FAULT_INSTANTS else "device error"
        text = f"{device}: {r.get('error')}"
    return Interval(
        Tier.FAULT.value, t, 0.0, value, detail={"kind": kind, "device": device, "text": text}
    )


def _behavior(
    run: tuple[dict[str, Any], str, float | None, dict[str, Any] | None], end: float, outcome: str
) -> Interval:
    r, phase, latency, answered = run
    onset = _num(r.get("t"))
    role = str(r.get("role") or "")
    return Interval(
        Tier.BEHAVIOR.value,
        onset,
        max(end - onset, 0.0),
        str(r.get("name") or ""),
        role=role,
        technique=str(r.get("technique") or ""),
        phase=phase,
        detail={
            "id": r.get("id"),
            "trigger": r.get("trigger"),
            "cause": r.get("cause"),
            "latency": latency,
            "outcome": outcome,
            "shape": r.get("shape"),
            "answered_with": r.get("answered_with"),
            "seq": r.get("seq"),
            # the shape event this response answered: its confidence, window and time
            "shape_confidence": None if answered is None else answered.get(Key.CONFIDENCE),
            "shape_window": None if answered is None else answered.get("window"),
            "shape_t": None if answered is None else answered.get("t"),
        },
    )


def _with_phases(intervals: list[Interval]) -> list[Interval]:
    """Every interval gets the story phase at its onset ("" before and after the story)."""
    phases = sorted((iv.onset, iv.end, iv.value) for iv in intervals if iv.tier == Tier.PHASE)
    out = []
    for iv in intervals:
        if iv.tier == Tier.PHASE:
            out.append(replace(iv, phase=iv.value))
        elif not iv.phase:
            here = next((p for a, b, p in phases if a - 1e-9 <= iv.onset < b - 1e-9), "")
            out.append(replace(iv, phase=here))
        else:
            out.append(iv)
    return out


def sessions(paths: Iterable[str | Path]) -> list[SessionData]:
    """Load several logs (in the order given)."""
    return [load_session(p) for p in paths]
