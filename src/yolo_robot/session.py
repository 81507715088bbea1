"""The session loop: a clock, a body, a planner and a log, tick after tick.

Each tick reads the sensors, asks the planner, writes the lights (when they change) and the
wheels (every tick, which also feeds a watchdog), and logs every event. Every way out —
the end of the story, STOP, Ctrl-C, SIGTERM, an exception anywhere — stops the motors,
turns the lights off and logs why the session ended.
"""

from __future__ import annotations

import os
import queue
import random
import signal
import threading
import time
import uuid
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

from yolo_robot import __version__, checks
from yolo_robot.behaviors import STILL, Behavior
from yolo_robot.body.base import Body
from yolo_robot.characters.model import Character
from yolo_robot.clock import Clock
from yolo_robot.color import LightState
from yolo_robot.events import FAULT_TYPES, EndReason, Event, EventType
from yolo_robot.hooks import Hooks
from yolo_robot.kinematics import WheelCommand, wheel_command
from yolo_robot.log import SCHEMA_VERSION, SessionLog
from yolo_robot.planner import Decision, Planner, Sensors
from yolo_robot.provenance import (
    character_setup,
    git_setup,
    library_versions,
    os_setup,
    recognizer_setup,
)
from yolo_robot.shapes.base import Recognizer
from yolo_robot.vocab import RecognitionMode

__all__ = [
    "ASKED_TO_STOP",
    "DEFAULT_RATE",
    "STOP_SIGNALS",
    "PathRecorder",
    "Session",
    "SessionResult",
    "TimingStats",
    "new_session_id",
]

DEFAULT_RATE = 50.0


@dataclass(frozen=True)
class TimingStats:
    """How the control loop kept time (real-time runs)."""

    ticks: int
    skipped: int
    p50_late_ms: float
    p99_late_ms: float
    max_late_ms: float
    wall_seconds: float
    cpu_seconds: float

    @property
    def cpu_share(self) -> float:
        return self.cpu_seconds / self.wall_seconds if self.wall_seconds > 0 else 0.0


@dataclass(frozen=True)
class SessionResult:
    reason: str
    ticks: int
    seconds: float
    events: int
    timing: TimingStats


def _percentile(values: list[float], q: float) -> float:
    if not values:
        return 0.0
    s = sorted(values)
    k = min(len(s) - 1, max(0, round(q * (len(s) - 1))))
    return s[k]


def _flashes(sync: Behavior | None) -> list[list[float]] | None:
    """The sync pattern's (on, off) times, so a re-run flashes the same pattern."""
    flashes = getattr(sync, "flashes", None) if sync is not None else None
    return None if flashes is None else [[float(a), float(b)] for a, b in flashes]


def _ms(t: float) -> int:
    return round(t * 1000)


class PathRecorder:
    """The raw movement of a session, kept compactly so recognition can be redone.

    A touch's optical-sensor motion (the counts the planner summed, tick by tick) becomes
    one ``path`` event (``source: "touch"``) written just after its ``touch_end``; the wheel
    commands of one behaviour become one ``path`` event (``source: "drive"``) when it ends.
    Times are whole milliseconds, delta-encoded (``dt``: from ``t0``, then from the
    previous sample); counts are the sensor's own per-tick integers (``dx``, ``dy``);
    wheels are signed duties in per mille, one triple per change.
    """

    def __init__(self) -> None:
        self._touch: tuple[Event, list[int], list[int], list[int], int] | None = None
        self._drive: tuple[int | None, Event | None, list[int], list[list[int]], int] = (
            None,
            None,
            [],
            [],
            0,
        )
        #: The last wheel command and its per-mille duties (made again only when it changes).
        self._wheels: WheelCommand | None = None
        self._signed: list[int] = []

    def tick(
        self,
        t: float,
        held_before: bool,
        motion: tuple[int, int],
        decision: Decision,
        run_id: int | None,
        wheels: WheelCommand,
    ) -> Sequence[Event]:
        """The path events this tick completes (call after the decision is logged)."""
        if held_before and self._touch is not None and (motion[0] or motion[1]):
            ev, dt, dx, dy, last = self._touch
            ms = _ms(t)
            dt.append(ms - last)
            dx.append(int(motion[0]))
            dy.append(int(motion[1]))
            self._touch = (ev, dt, dx, dy, ms)
        if not decision.events and run_id == self._drive[0] and wheels is self._wheels:
            # Most ticks: no event, the same behaviour, the same command as the tick
            # before, which the code below has already compared: nothing to record.
            return ()
        out: list[Event] = []
        for event in decision.events:
            if event.type == EventType.TOUCH_START:
                self._touch = (event, [], [], [], _ms(event.t))
            elif event.type == EventType.TOUCH_END:
                path = self.touch_path(t, event, complete=True)
                if path is not None:
                    out.append(path)
        rid, start, dts, duties, last = self._drive
        if run_id != rid:
            flushed = self.drive_path(t)
            if flushed is not None:
                out.append(flushed)
            begin = next(
                (
                    e
                    for e in decision.events
                    if e.type == EventType.BEHAVIOR_START and e.fields.get("id") == run_id
                ),
                None,
            )
            self._drive = (run_id, begin, [], [], _ms(t))
            rid, start, dts, duties, last = self._drive
        if wheels is not self._wheels:  # a new command only when the motion changed
            self._wheels = wheels
            self._signed = [round(d * 1000) for d in wheels.signed()]
        signed = self._signed
        changed = not duties or duties[-1] != signed
        if run_id is not None and changed and (duties or any(signed)):
            ms = _ms(t)
            dts.append(ms - last)
            duties.append(signed)
            self._drive = (rid, start, dts, duties, ms)
        return out

    def touch_path(self, t: float, cause: Event | None, *, complete: bool) -> Event | None:
        """The open touch's path event (None when no touch is open)."""
        if self._touch is None:
            return None
        start, dt, dx, dy, _ = self._touch
        self._touch = None
        fields: dict[str, Any] = {
            "source": "touch",
            "t0": round(start.t, 6),
            "dt": dt,
            "dx": dx,
            "dy": dy,
        }
        if not complete:
            fields["complete"] = False
        return Event(t, EventType.PATH, fields, cause=cause or start)

    def drive_path(self, t: float) -> Event | None:
        """The wheel commands of the behaviour that ran until now (None if it never moved)."""
        rid, start, dts, duties, _ = self._drive
        self._drive = (None, None, [], [], _ms(t))
        if rid is None or not any(any(d) for d in duties):
            return None
        t0 = (start.t if start is not None else t) + 0.0
        return Event(
            t,
            EventType.PATH,
            {
                "source": "drive",
                "behavior_id": rid,
                "t0": round(t0, 6),
                "dt": dts,
                "wheels": duties,
            },
            cause=start,
        )

    def finish(self, t: float) -> list[Event]:
        """What is still open when the session ends (a touch still held is incomplete)."""
        out = [e for e in (self.drive_path(t), self.touch_path(t, None, complete=False)) if e]
        return out


def new_session_id() -> str:
    """A random session id: unique across robots and days, and says nothing about anyone."""
    return uuid.uuid4().hex[:12]


#: Signals that end a session cleanly (motors off, ``session_end`` with the signal's name).
STOP_SIGNALS: tuple[signal.Signals, ...] = tuple(
    getattr(signal, name)
    for name in ("SIGTERM", "SIGINT", "SIGHUP", "SIGQUIT")
    if hasattr(signal, name)  # Windows has no SIGHUP or SIGQUIT
)
#: Session end reasons that are a stop somebody asked for, not a failure (exit code 0).
ASKED_TO_STOP = frozenset(
    {
        EndReason.SIGTERM,
        EndReason.SIGINT,
        EndReason.SIGHUP,
        EndReason.SIGQUIT,
        EndReason.INTERRUPTED,
    }
)


class _Stop(Exception):
    """Raised inside the loop to leave it at once (a signal or a stop request)."""


@dataclass
class Session:
    """One run of a character on a body, from the first tick to a safe stop.

    Args:
        character: the character the robot plays.
        body: the body it plays on (the robot, the simulator, a fake).
        clock: the session's clock; resolved by `launch.build_session` (the one place that chooses
            the clock, the seed and the log): a session has no defaults of its own for them.
        seed: the seed of every random choice (logged: the session can be re-run).
        log: the session's log.
        recognizer: the shape recogniser; None: no shapes are recognised.
        rate: control-loop ticks per second.
        max_seconds: the session-time limit; None: none.
        handle_signals: end cleanly on SIGINT/SIGTERM (the main thread only).
        metadata: more ``session_start`` fields.
        tick_listeners: called after each tick with the session and the planner's decision.
        session_id: the session's id (a new one by default).
        sync: a light pattern flashed before the first touch and after the goodbye (study mode), so
            that a video can be aligned with the log; None: no sync flashes.
        hooks: functions to call on its events.
        recognition: ``gesture`` or ``windows`` (see `Planner`); None: the character's
            ``general.recognition``.
        late_tick_ms: a tick later than this (ms, real clocks) is a ``late_ticks`` fault in the log;
            at most one such event a second (with a count).
        stall_ms: a tick this late is marked a stall.
    """

    character: Character
    body: Body
    clock: Clock
    seed: int
    log: SessionLog
    recognizer: Recognizer | None = None
    rate: float = DEFAULT_RATE
    max_seconds: float | None = None
    handle_signals: bool = False
    metadata: dict[str, Any] = field(default_factory=dict)
    tick_listeners: list[Callable[[Session, Decision], None]] = field(default_factory=list)
    session_id: str = field(default_factory=new_session_id)
    sync: Behavior | None = None
    hooks: Hooks | None = None
    recognition: RecognitionMode | None = None
    late_tick_ms: float = 100.0
    stall_ms: float = 1000.0

    def __post_init__(self) -> None:
        try:  # the ranges every reader of its log checks too (declared in checks)
            self.rate = checks.rate(self.rate)
            self.seed = checks.seed(self.seed)
            if self.max_seconds is not None:
                self.max_seconds = checks.time_limit(self.max_seconds)
        except checks.Invalid as exc:
            raise ValueError(f"the session's rate, seed or time limit: {exc}") from None
        self.planner = Planner(
            self.character,
            self.recognizer,
            random.Random(self.seed),
            sync=self.sync,
            recognition=self.recognition,
        )
        self.now = 0.0
        self.ticks = 0
        self._stop_reason: str | None = None
        self._finishing = False
        self._calls: queue.SimpleQueue[Callable[[], None]] = queue.SimpleQueue()
        self._light: LightState | None = None
        self._motion = STILL
        self.wheels: WheelCommand = wheel_command(0, 0, 0)
        #: What the body reported in the latest tick (a live sensor view reads it).
        self.sensors = Sensors()
        self.paths = PathRecorder()
        #: Late ticks not yet logged: (count, worst lateness s, ticks skipped), and when
        #: the last ``late_ticks`` event was written (session time).
        self._late: tuple[int, float, int] = (0, 0.0, 0)
        self._late_logged = float("-inf")

    # -- control from other threads -------------------------------------------------------
    def request_stop(self, reason: str = EndReason.STOP) -> None:
        """Ask the loop to end at its next tick (thread-safe); the first reason is kept
        (a SIGHUP followed by the server's own shutdown ends the session as ``sighup``).

        Args:
            reason: the end reason logged (`EndReason.STOP` by default).
        """
        if self._stop_reason is None:
            self._stop_reason = reason

    def call_soon(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` in the loop's thread at the start of the next tick (thread-safe).

        Args:
            fn: what to run (no arguments).
        """
        self._calls.put(fn)

    # -- the loop -----------------------------------------------------------------------
    def _write(self, event: Event) -> None:
        self.log.write(event)
        if self.hooks:
            for error in self.hooks.dispatch(event, self):
                self.log.write(error)

    def _start_event(self) -> Event:
        return Event(
            0.0,
            EventType.SESSION_START,
            {
                "schema_version": SCHEMA_VERSION,
                "session_id": self.session_id,
                "started_at": self.log.wall_clock(),
                "software": f"yolo-robot {__version__}",
                "character": self.character.name,
                "character_source": self.character.source,
                **character_setup(self.character),
                "seed": self.seed,
                "clock": self.clock.name,
                "rate": self.rate,
                "recognition": self.planner.recognition,
                "max_seconds": self.max_seconds,
                "body": self.body.name,
                "shapes_model": recognizer_setup(self.recognizer),
                "sync_flashes": _flashes(self.sync),
                "versions": library_versions(),
                "os": os_setup(),
                "git": git_setup(),
                "body_info": self.body.describe(),
                **self.metadata,
            },
        )

    def run(self) -> SessionResult:
        """Run until the story ends or something stops it; always leaves the robot safe."""
        reason: str = EndReason.ERROR
        lateness: list[float] = []
        skipped = 0
        wall0, cpu0 = time.monotonic(), time.process_time()
        self.log.open()
        with self._signals():
            try:
                self.body.open()
                self._write(self._start_event())
                self.clock.start()
                n = 0
                real = self.clock.name != "virtual"
                while True:
                    t = n / self.rate
                    late = self.clock.wait_until(t)
                    if real:
                        lateness.append(late)
                    if self._stop_reason is not None:  # came while waiting: no more drive
                        raise _Stop(self._stop_reason)
                    self.now = t
                    if real:
                        self._note_late(t, late)
                    self._tick(t)
                    if self.planner.ended:
                        reason = self.planner.end_reason
                        break
                    if self._stop_reason is not None:
                        raise _Stop(self._stop_reason)
                    if self.max_seconds is not None and t >= self.max_seconds:
                        reason = EndReason.TIME_LIMIT
                        break
                    n += 1
                    if real and late * self.rate >= 1.0:
                        behind = int(late * self.rate)
                        n += behind
                        skipped += behind
            except _Stop as stop:
                reason = str(stop)
            except KeyboardInterrupt:
                reason = EndReason.INTERRUPTED
            except BaseException as exc:
                reason = f"error: {type(exc).__name__}: {exc}"
                raise
            finally:
                # Whatever happened above, even a second signal while handling the first,
                # the robot is stopped and the end is logged before anything else.
                self._finishing = True
                self._finish(reason)
        wall, cpu = time.monotonic() - wall0, time.process_time() - cpu0
        timing = TimingStats(
            ticks=self.ticks,
            skipped=skipped,
            p50_late_ms=_percentile(lateness, 0.50) * 1000,
            p99_late_ms=_percentile(lateness, 0.99) * 1000,
            max_late_ms=max(lateness, default=0.0) * 1000,
            wall_seconds=wall,
            cpu_seconds=cpu,
        )
        return SessionResult(reason, self.ticks, self.now, len(self.log.records), timing)

    def _note_late(self, t: float, late: float) -> None:
        """Log ticks later than ``late_tick_ms``: at most one event a second, counting."""
        count, worst, skipped = self._late
        if late * 1000 >= self.late_tick_ms:
            count, worst = count + 1, max(worst, late)
            skipped += int(late * self.rate)
        if count and t - self._late_logged >= 1.0:
            fields = {
                "count": count,
                "late_ms": round(worst * 1000, 1),
                "skipped": skipped,
                "stall": worst * 1000 >= self.stall_ms,
                "threshold_ms": self.late_tick_ms,
            }
            self._write(Event(t, EventType.LATE_TICKS, fields))
            self._late_logged = t
            count, worst, skipped = 0, 0.0, 0
        self._late = (count, worst, skipped)

    def _device_error(self, t: float, device: str, exc: Exception) -> None:
        """A driver failed: on the record before the session stops (the robot is safe)."""
        fields = {"device": device, "error": f"{type(exc).__name__}: {exc}", "then": "stop"}
        self._write(Event(t, EventType.DEVICE_ERROR, fields))

    def _tick(self, t: float) -> None:
        calls = self._calls
        while not calls.empty():  # not get_nowait's queue.Empty: raised every tick, it costs
            calls.get_nowait()()
        self.body.advance(t)
        touched, motion = self.body.touch.is_touched(), self.body.optical.read_motion()
        sensors = self.sensors
        if touched != sensors.touched or motion != sensors.motion:  # most ticks: as before
            sensors = self.sensors = Sensors(touched, motion)
        for fault in self.body.take_faults():  # sensor lost, back, reports dropped…
            fields: dict[str, Any] = dict(fault.detail)
            if fault.device:
                fields = {"device": fault.device, **fields}
            kind = fault.kind if fault.kind in FAULT_TYPES else EventType.DEVICE_ERROR
            if kind != fault.kind:  # a plug-in device's own kind of fault: kept, by name
                fields.setdefault("error", fault.kind)
            self._write(Event(t, EventType(kind), fields))
        held_before = self.planner.held and not self.planner.ended
        decision = self.planner.tick(t, sensors)
        if decision.motion is not self._motion and decision.motion != self._motion:
            m = self._motion = decision.motion
            self.wheels = wheel_command(m.x, m.y, m.speed)
        try:
            self.body.wheels.drive(self.wheels)
        except Exception as exc:
            self._device_error(t, "wheels", exc)
            raise
        if decision.light is not self._light and decision.light != self._light:
            try:
                self.body.lights.show(decision.light)
            except Exception as exc:
                self._device_error(t, "lights", exc)
                raise
            self._light = decision.light
        self.ticks += 1
        for event in decision.events:
            self._write(event)
        run = self.planner.current
        for event in self.paths.tick(
            t, held_before, sensors.motion, decision, run.id if run else None, self.wheels
        ):
            self._write(event)
        for listener in self.tick_listeners:
            listener(self, decision)

    def _finish(self, reason: str) -> None:
        """Stop the robot first, then record why; neither may prevent the other.

        Signals stay caught while this runs (a second Ctrl-C only records itself), so
        nothing interrupts the stop half-way.
        """
        self._finishing = True
        self.body.safe_stop()
        try:
            for event in self.planner.stop(self.now, reason):
                self._write(event)
            for event in self.paths.finish(self.now):
                self._write(event)
            self._write(
                Event(
                    self.now,
                    EventType.SESSION_END,
                    {
                        "reason": reason,
                        "ticks": self.ticks,
                        "story_seconds": round(self.planner.story_time(self.now), 6),
                    },
                )
            )
        finally:
            try:
                self.body.close()
            finally:
                self.log.close()

    @contextmanager
    def _signals(self) -> Iterator[None]:
        """Turn the stop signals into a clean stop (Python's default for SIGTERM, SIGHUP and
        SIGQUIT ends the process without cleanup, leaving a PWM line at whatever level it had:
        an SSH drop sends SIGHUP to a robot run by hand)."""
        if not self.handle_signals or threading.current_thread() is not threading.main_thread():
            yield
            return

        def handler(signum: int, frame: FrameType | None) -> None:
            name = signal.Signals(signum).name.lower()
            if self._finishing:
                return
            self._stop_reason = name
            raise _Stop(name)

        previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
        try:
            yield
        finally:
            for s, h in previous.items():
                signal.signal(s, h)


def session_log_name(character: str, seed: int) -> str:
    """``20260514-101500-mickey-seed3.jsonl``: the log name when only a folder is given."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    safe = "".join(c if c.isalnum() or c in "-_" else "-" for c in character.lower())
    return f"{stamp}-{safe}-seed{seed}.jsonl"


#: Overrides `default_log_dir` (tests point it at a temporary folder).
LOG_DIR_ENV = "YOLO_ROBOT_LOG_DIR"


def default_log_dir(env: Mapping[str, str] | None = None) -> Path:
    """Where ``yolo-robot sim`` (and ``make sim``) keep every session's log: ``$YOLO_ROBOT_LOG_DIR``
    if set; in a checkout (the package under ``src/`` beside ``pyproject.toml`` and
    ``.git``), its git-ignored ``logs/``; elsewhere the user's data folder,
    ``$XDG_DATA_HOME/yolo-robot/logs`` (``~/.local/share/yolo-robot/logs``)."""
    env = os.environ if env is None else env
    if env.get(LOG_DIR_ENV):
        return Path(env[LOG_DIR_ENV])
    root = Path(__file__).resolve().parents[2]
    if (root / "pyproject.toml").is_file() and (root / ".git").exists():
        return root / "logs"
    data = env.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data) / "yolo-robot" / "logs"


def default_log_name(character: str, seed: int) -> str:
    """The log path when none is given: ``logs/<session_log_name>``."""
    return os.path.join("logs", session_log_name(character, seed))
