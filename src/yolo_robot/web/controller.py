"""The panel's controller: runs sessions in a background thread and shows them to the page.

The web layer never touches the engine directly. It calls this controller, which is safe to
call from any thread: every change to a running session goes through ``Session.call_soon``
(it runs in the loop's own thread at the next tick), and what the page shows is a snapshot
dict that the loop publishes each tick by one reference assignment. So the loop never waits
for the page, and a slow or gone browser can only miss snapshots, never stall the robot.

The same controller wraps any ``Body``: the simulator (where the page is the child's hand)
or a real robot (where the page watches, triggers behaviours and can always STOP it).
Each session is its `SessionSpec` built by ``build_session`` and
run by a `SessionThread`; what the page sees is a
`Snapshot`. Tests give it a
`ManualTime` (``wall=``) and step session time instead of sleeping.
"""

from __future__ import annotations

import contextlib
import json
import re
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot import DEFAULT_CHARACTER
from yolo_robot.behaviors import Behavior
from yolo_robot.body.base import Body
from yolo_robot.body.sim import COUNTS_PER_METRE, ROBOT_DIAMETER, SimBody, SimWorld
from yolo_robot.characters import Character, find_character, list_characters
from yolo_robot.characters.loader import load_character_text
from yolo_robot.characters.model import behavior_catalogue
from yolo_robot.clock import AdjustableClock, Clock, ManualTime, RealClock
from yolo_robot.errors import CharacterError, PanelError
from yolo_robot.events import EndReason, EventType, Key
from yolo_robot.launch import SessionSpec, SessionThread, build_session
from yolo_robot.planner import Decision
from yolo_robot.session import DEFAULT_RATE, Session
from yolo_robot.shapes.base import Recognizer
from yolo_robot.web.hand import MAX_MOVE_COUNTS, SimulatedHand
from yolo_robot.web.snapshot import Snapshot, live_snapshot, page_event, seconds_or_none

if TYPE_CHECKING:
    from yolo_robot.research.study import StudyInfo

__all__ = [
    "MAX_MOVE_COUNTS",
    "MAX_UPLOAD_BYTES",
    "SPEEDS",
    "ClockFactory",
    "PanelController",
    "PanelError",
    "behavior_catalogue",
]

#: Makes each session's clock from the panel's speed and pause when it starts.
ClockFactory = Callable[[float, bool], Clock]
#: Time speeds the page may choose (a simulated body only).
SPEEDS: tuple[float, ...] = (1.0, 2.0, 10.0)
#: Largest character upload accepted, in bytes of UTF-8 text.
MAX_UPLOAD_BYTES = 64 * 1024
#: How many recent events a newly connected page gets, and how many are kept at most.
EVENT_BACKLOG = 2000
#: Sessions of this run the panel lists for download (the oldest drop off the list; their
#: files stay where they were written).
MAX_LISTED_SESSIONS = 500
#: Sessions without a log file (no log folder) whose records stay in memory to be served;
#: older ones drop off the list (a panel that must keep every log is given a folder).
MAX_SESSIONS_IN_MEMORY = 20


def _jsonl(records: list[dict[str, Any]]) -> str:
    """Records as the log file has them: one compact JSON object a line."""
    return "".join(json.dumps(r, ensure_ascii=False, separators=(",", ":")) + "\n" for r in records)


def _safe_label(name: str) -> str:
    """A file name from the page reduced to something harmless to display."""
    cleaned = re.sub(r"[^A-Za-z0-9._ -]", "", name)[:80].strip()
    return cleaned or "upload.toml"


@dataclass
class _Kept:
    """One session of this run as the panel lists it, kept up to date by its own log."""

    character: str
    session: Session | None = None
    started: str | None = None
    ended: str | None = None
    events: int = 0

    def see(self, record: dict[str, Any]) -> None:
        self.events += 1
        if record.get("type") == EventType.SESSION_START:
            self.started = record.get("wall")
        elif record.get("type") == EventType.SESSION_END:
            self.ended = record.get("wall")


@dataclass
class _Live:
    """One session and what belongs to it."""

    session: Session
    clock: Clock
    world: SimWorld | None
    thread: SessionThread
    generation: int
    #: The page's hand on this session's robot: whether it holds it lives there.
    hand: SimulatedHand


class PanelController:
    """Starts, stops and steers sessions of one character on one kind of body."""

    def __init__(
        self,
        character: Character | str = DEFAULT_CHARACTER,
        *,
        make_body: Callable[[], Body] | None = None,
        recognizer: Recognizer | None = None,
        rate: float = DEFAULT_RATE,
        seed: int | None = None,
        adjustable_time: bool | None = None,
        log_dir: str | Path | None = None,
        study: StudyInfo | None = None,
        fsync: bool | None = None,
        spec: SessionSpec | None = None,
        wall: ManualTime | None = None,
        session_nice: int | None = None,
        clock_factory: ClockFactory | None = None,
        simulated: bool | None = None,
    ) -> None:
        """``spec``, when given, is what every session is made of (its character, seed,
        rate, recogniser, log folder, study metadata), instead of the other arguments;
        the body comes from ``make_body`` (None: the simulator `build_session` makes,
        its child played from the spec's scenario with the session's seed, so the
        session re-runs from its log) and the clock from ``clock_factory(speed, paused)``
        (None: an `AdjustableClock` where time may be adjusted, else the real clock).
        ``simulated`` (default: no ``make_body``) says whether the page shows the mat.
        ``wall`` (tests) is the wall time of the adjustable clock: a `ManualTime`
        the test steps, so a panel test runs in exact session time, without sleeping.
        ``session_nice``: each session's thread runs at that nice value (a simulated robot
        sharing a laptop, see ``SessionThread``)."""
        self.wall = wall
        self.session_nice = session_nice
        if spec is None:
            spec = SessionSpec(
                find_character(character) if isinstance(character, str) else character,
                recognizer=recognizer,
                rate=rate,
                seed=seed,
                log_dir=log_dir,
                study=study,
                fsync=fsync,
            )
        #: Every session started here is this, with its own body, clock and listeners.
        self.spec = replace(spec, metadata={"app": "web-panel", **spec.metadata}, max_seconds=None)
        self.character = spec.character
        #: The study metadata of every session started here (header, sync, log name).
        self.study = spec.study
        self._make_body = make_body
        self.simulated = make_body is None if simulated is None else simulated
        self.recognizer = spec.recognizer
        #: Speed and pause only make sense where no real wheels turn.
        self.adjustable_time = self.simulated if adjustable_time is None else adjustable_time
        self._clock_factory = clock_factory or self._default_clock
        self._lock = threading.RLock()
        self._start_lock = threading.Lock()
        #: Guards ``_stop_epoch`` and the hand-over of ``_live`` to a new session, and
        #: nothing slow: ``stop()`` takes only this lock, so it never waits for a restart.
        #: Re-entrant: a signal handler in the main thread may call ``stop()`` while the
        #: main thread is inside it (the HTTP STOP runs in the event loop's thread).
        self._stop_lock = threading.RLock()
        #: Bumped by every ``stop()``: a start that began before the latest stop is void.
        self._stop_epoch = 0
        self._live: _Live | None = None
        self._generation = 0
        self._speed = 1.0
        self._paused = False
        self._status = "stopped"
        self._end_reason = ""
        self._stop_reason: str = EndReason.PANEL_STOP
        self._snapshot: dict[str, Any] = {}
        #: The latest tick's view, spelled as a dict only when someone reads it: at 50 Hz
        #: with nobody watching (a robot without a page open), building a JSON frame each
        #: tick was half of a tick's CPU.
        self._unread: tuple[int, dict[str, Any], Snapshot] | None = None
        self._snap_lock = threading.Lock()
        self._snap_seq = 0
        self._wake_key: tuple[bool, int, str] = (False, 0, "")
        self._events: deque[tuple[int, dict[str, Any]]] = deque(maxlen=EVENT_BACKLOG)
        #: Every session started here, oldest first: listed and served for download.
        self._sessions: deque[_Kept] = deque(maxlen=MAX_LISTED_SESSIONS)
        self._event_seq = 0
        self._last_shape: dict[str, Any] | None = None
        self._catalogue = behavior_catalogue(self.character)
        self.config_version = 1
        #: Called (from the session thread) when something a person reacts to changes: a
        #: touch, a new behaviour, the session's status. They must only schedule work
        #: elsewhere and return at once (the app wakes its senders with them).
        self.wakers: list[Callable[[], None]] = []
        #: Called (from the session thread) with every log record as it is written, after
        #: the page's own copy: the hub's robot client journals and sends them from here.
        #: They must return at once and never raise.
        self.event_listeners: list[Callable[[dict[str, Any]], None]] = []
        self._publish_idle()

    def _default_clock(self, speed: float, paused: bool) -> Clock:
        if self.adjustable_time:
            return AdjustableClock(speed, paused=paused, wall=self.wall)
        return RealClock()

    @property
    def rate(self) -> float:
        """The control rate of the sessions (Hz)."""
        return self.spec.rate

    # -- sessions -------------------------------------------------------------------------
    def start(self) -> None:
        """Start a new session (stopping the one that runs, if any).

        A ``stop()`` that arrives at any moment of a restart (while the old session is
        joined, the body made, the new thread started) wins: no session of this start
        runs after it. The epoch read here is what a later stop invalidates.
        """
        with self._stop_lock:
            epoch = self._stop_epoch
        with self._start_lock:
            with self._lock:
                old, self._live = self._live, None
            if old is not None:
                # Joined outside the data lock: the old loop takes it to publish its end.
                self._end(old, EndReason.RESTART, wait=True)
            if self._stop_epoch != epoch:
                with self._lock:
                    self._cancelled()
                return
            # Made outside the data lock: opening a robot may take a while, and the page's
            # event loop takes that lock (a STOP over HTTP must be answered meanwhile).
            body = self._make_body() if self._make_body is not None else None
            with self._lock:
                self._begin(epoch, body)

    def _cancelled(self) -> None:
        """A stop came during the restart: no new session; the page shows the stop."""
        self._status = "ended"
        self._end_reason = self._stop_reason
        self._publish_idle()
        self._wake()

    def _begin(self, epoch: int, body: Body | None) -> None:
        self._generation += 1
        clock = self._clock_factory(self._speed, self._paused)
        # the panel's own settings when this session started (speed and pause change time)
        panel = {
            "speed": self._speed,
            "paused": self._paused,
            "adjustable_time": self.adjustable_time,
            "simulated": self.simulated,
        }
        kept = _Kept(self.character.name)
        session = build_session(
            replace(
                self.spec,
                character=self.character,
                study=self.study,
                body=body,
                clock=clock,
                metadata={**self.spec.metadata, "panel": panel},
                log_listeners=(kept.see, self._on_event),
                tick_listeners=(self._on_tick,),
            )
        )
        kept.session = session
        world = session.body.world if isinstance(session.body, SimBody) else None
        self._events.clear()
        self._last_shape = None
        self._keep(kept)
        thread = SessionThread(
            session, on_end=lambda reason: self._ended(session, reason), nice=self.session_nice
        )
        hand = SimulatedHand(session, world, lambda: thread.alive)
        live = _Live(session, clock, world, thread, self._generation, hand)
        with self._stop_lock:
            # Checked and handed over in one step with stop()'s bump-and-read: either the
            # stop sees this session (and ends it), or this sees the stop.
            stopped_meanwhile = self._stop_epoch != epoch
            self._live = live
        if stopped_meanwhile:
            session.request_stop(self._stop_reason)
        self._status = "running"
        self._end_reason = ""
        self._publish(session, live)
        thread.start()

    def _ended(self, session: Session, reason: str) -> None:
        """In the session thread, after the session ended: the page shows why."""
        with self._lock:
            live = self._live
            if live is not None and live.session is session:
                self._status = "ended"
                self._end_reason = reason
                self._publish(session, live, stopped=True)

    def stop(self, reason: str = EndReason.PANEL_STOP) -> None:
        """Stop the wheels and end the session now; safe to call at any time, repeatedly.

        Also voids every start in progress (see ``start``), so a STOP is never lost in a
        restart. Never waits for a restart or a session thread.
        """
        with self._stop_lock:
            self._stop_epoch += 1
            self._stop_reason = reason
            live = self._live
        if live is not None:
            self._end(live, reason, wait=False)

    @staticmethod
    def _end(live: _Live, reason: str, *, wait: bool) -> None:
        live.thread.stop(reason)
        if wait:
            live.thread.join(timeout=5.0)

    def shutdown(self) -> None:
        """Stop the session and wait for its thread (the server is going away)."""
        with self._start_lock:
            live = self._live
            if live is not None:
                self._end(live, EndReason.SHUTDOWN, wait=True)

    @property
    def running(self) -> bool:
        live = self._live
        return live is not None and live.thread.alive

    def wait_ended(self, timeout: float = 5.0) -> bool:
        """Wait for the session thread to finish (tests, shutdown)."""
        live = self._live
        if live is None:
            return True
        return live.thread.join(timeout)

    # -- characters -----------------------------------------------------------------------
    def character_names(self) -> list[str]:
        return list_characters()

    def choose_character(self, name: str) -> None:
        """Switch to a shipped character by name (never a path) and start afresh."""
        if name not in list_characters():
            raise PanelError(f"no character named {name!r}")
        self._apply_character(find_character(name))

    def upload_character(self, text: str, filename: str = "upload.toml") -> Character:
        """Validate an uploaded character; apply it only when it has no problem at all."""
        if len(text.encode("utf-8")) > MAX_UPLOAD_BYTES:
            raise PanelError(f"the file is larger than {MAX_UPLOAD_BYTES // 1024} KiB")
        try:
            character = load_character_text(text, _safe_label(filename))
        except CharacterError as exc:
            raise PanelError(str(exc)) from None
        self._apply_character(character)
        return character

    def _apply_character(self, character: Character) -> None:
        with self._lock:
            self.character = character
            self._catalogue = behavior_catalogue(character)
            self.config_version += 1
        self.start()

    # -- study codes ----------------------------------------------------------------------
    def set_study(
        self,
        participant: str,
        condition: str,
        consent_date: str = "",
        assent: str = "",
        age: str = "",
    ) -> None:
        """Set the child's codes and consent ("" for none) and start a new session with
        them, so that its header and log name are right from the first event. They are
        checked as on the command line: a participant code not matching the study's pattern
        is refused (it may be a name), study mode needs the consent date; the study's own
        metadata, experimenter, study mode and sync stay as the command gave them.
        """
        from yolo_robot.research.study import StudyError, StudyInfo

        old = self.study or StudyInfo()
        try:
            study = replace(
                old,
                participant_id=participant or None,
                condition=condition or None,
                consent_date=consent_date or None,
                assent=assent or None,
                age=age or None,
            )
        except StudyError as exc:
            raise PanelError(str(exc)) from None
        with self._lock:
            self.study = study
            self.config_version += 1
        self.start()

    # -- the child's hand (simulated body) ---------------------------------------------------
    def _hand(self) -> SimulatedHand:
        live = self._live
        if live is None:
            raise PanelError("no session is running: press Start")
        return live.hand

    def hold(self) -> None:
        self._hand().hold()

    def release(self) -> None:
        self._hand().release()

    def move(self, dx: float, dy: float) -> None:
        """Move the held robot by a hand movement in optical-sensor counts."""
        self._hand().move(dx, dy)

    # -- time -----------------------------------------------------------------------------
    def _adjustable(self) -> AdjustableClock | None:
        if not self.adjustable_time:
            raise PanelError("time speed and pause are only for the simulator")
        live = self._live
        return live.clock if live is not None and isinstance(live.clock, AdjustableClock) else None

    def set_speed(self, speed: float) -> None:
        if speed not in SPEEDS:
            raise PanelError(f"speed must be one of {', '.join(f'{s:g}' for s in SPEEDS)}")
        clock = self._adjustable()
        self._speed = float(speed)
        if clock is not None:
            clock.set_speed(speed)
        self._republish()

    def set_paused(self, paused: bool) -> None:
        clock = self._adjustable()
        self._paused = paused
        if clock is not None:
            if paused:
                clock.pause()
            else:
                clock.resume()
        self._republish()

    # -- Wizard of Oz -----------------------------------------------------------------------
    def play(self, behavior_id: str) -> None:
        """Play one of the character's behaviours now, interrupting what runs."""
        behavior = self._catalogue.get(behavior_id)
        if behavior is None:
            raise PanelError(f"the character has no behaviour {behavior_id!r}")
        self._play_now(behavior)

    def try_behavior(self, behavior: Behavior) -> None:
        """Play a behaviour the designer built (checked by the loader) now, starting a
        session first if none runs: the designer's "Try it"."""
        if not self.running:
            self.start()
        self._play_now(behavior)

    def _play_now(self, behavior: Behavior) -> None:
        live = self._live
        if live is None or not live.thread.alive:
            raise PanelError("no session is running: press Start")
        session = live.session
        session.call_soon(lambda: session.planner.play(session.now, behavior))

    def characters_changed(self) -> None:
        """The characters folder changed (the designer saved): pages redraw their list."""
        with self._lock:
            self.config_version += 1

    # -- what the page sees -----------------------------------------------------------------
    def config(self) -> dict[str, Any]:
        """What the page needs to draw its controls; changes with ``config_version``."""
        return {
            "version": self.config_version,
            "character": self.character.name,
            "character_source": self.character.source,
            "characters": list_characters(),
            "behaviours": [
                {"id": k, "name": b.name, "seconds": seconds_or_none(b.total_duration)}
                for k, b in self._catalogue.items()
            ],
            "simulated": self.simulated,
            "adjustable_time": self.adjustable_time,
            "speeds": list(SPEEDS),
            "robot_diameter": ROBOT_DIAMETER,
            "counts_per_metre": COUNTS_PER_METRE,
            "max_move_counts": MAX_MOVE_COUNTS,
            "max_upload_bytes": MAX_UPLOAD_BYTES,
            "story_seconds": self.character.creativity.total_seconds,
            "recognizer": self.recognizer is not None,
            "study": None if self.study is None else self.study.header(),
        }

    def snapshot(self) -> dict[str, Any]:
        """The latest published state (a dict that is never mutated after publication)."""
        unread = self._unread
        if unread is None:
            return self._snapshot
        seq, status, view = unread
        snap = {"seq": seq, **status, **view.to_json()}
        with self._snap_lock:
            if self._unread is unread:  # else a newer tick came meanwhile: it stays unread
                self._snapshot, self._unread = snap, None
        return snap

    @property
    def snapshot_seq(self) -> int:
        return self._snap_seq

    @property
    def event_seq(self) -> int:
        return self._event_seq

    def events_since(self, after: int, limit: int = 200) -> tuple[list[dict[str, Any]], int]:
        """Log events the panel numbered after ``after`` (oldest first, at most ``limit``),
        and the number of the last one returned (``after`` when none).

        The panel numbers events itself, across sessions: the log's own ``seq`` starts
        again at 0 with each session.
        """
        with self._lock:
            newer = [(n, e) for n, e in self._events if n > after][:limit]
        return [e for _, e in newer], (newer[-1][0] if newer else after)

    def trail_since(self, generation: int, index: int, limit: int = 4000) -> list[list[float]]:
        """Points of the simulated robot's path from ``index`` on (if still current), each
        ``[x, y, t, by_hand]``: metres, session seconds (the page fades old points), and 1
        where the child's hand moved it, 0 where its wheels drove it."""
        live = self._live
        if live is None or live.world is None or live.generation != generation:
            return []
        world = live.world
        trail = world.trail[index : index + limit]
        hands = world.trail_by_hand[index : index + limit]
        return [
            [round(x, 4), round(y, 4), round(t, 3), int(hand)]
            for (t, x, y), hand in zip(trail, hands, strict=False)
        ]

    def log_records(self) -> list[dict[str, Any]]:
        live = self._live
        return list(live.session.log.records) if live is not None else []

    def log_jsonl(self) -> str:
        return _jsonl(self.log_records())

    # -- every session's log ----------------------------------------------------------------
    def _keep(self, kept: _Kept) -> None:
        """List the new session; a past one whose log is in a file is served from there, so
        its records need not stay in memory."""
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
            kept = [k for k in self._sessions if k.session is not None]
        return [
            {
                "id": k.session.session_id,
                "character": k.character,
                "started": k.started,
                "ended": k.ended,
                "events": k.events,
                "download": f"/api/sessions/{k.session.session_id}/log",
            }
            for k in kept
            if k.session is not None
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
        return found.character, _jsonl(list(log.records)).encode("utf-8")

    # -- publication (session thread) -------------------------------------------------------
    def _on_event(self, record: dict[str, Any]) -> None:
        if record.get("type") == EventType.SHAPE:
            self._last_shape = {
                "shape": record.get("shape"),
                Key.CONFIDENCE.value: record.get(Key.CONFIDENCE),
                "t": record.get("t"),
                "window": record.get("window"),
                # a held shape in gesture mode: the path so far, shown but not answered
                "provisional": bool(record.get("provisional")),
            }
        with self._lock:
            self._event_seq += 1
            self._events.append((self._event_seq, page_event(record)))
        for listener in list(self.event_listeners):
            with contextlib.suppress(Exception):  # the network side must never hurt the loop
                listener(record)

    def _on_tick(self, session: Session, decision: Decision) -> None:
        live = self._live
        if live is not None and live.session is session:
            self._publish(session, live)

    def _republish(self) -> None:
        live = self._live
        if live is not None:
            self._publish(live.session, live)
        else:
            self._publish_idle()

    def _status_fields(self) -> dict[str, Any]:
        return {
            "status": self._status,
            "end_reason": self._end_reason,
            "speed": self._speed,
            "paused": self._paused,
            "character": self.character.name,
            "generation": self._generation,
            "config_version": self.config_version,
        }

    def _publish_idle(self) -> None:
        idle = Snapshot(
            robot=(0.0, 0.0) if self.simulated else None,
            time_left=self.character.creativity.total_seconds,
        )
        self._snap_seq += 1
        with self._snap_lock:
            self._snapshot = {"seq": self._snap_seq, **self._status_fields(), **idle.to_json()}
            self._unread = None

    def _wake(self) -> None:
        for waker in list(self.wakers):
            with contextlib.suppress(Exception):  # a gone page must never hurt the loop
                waker()

    def _publish(self, session: Session, live: _Live, *, stopped: bool = False) -> None:
        """Build and publish the snapshot; ``stopped``: the body has been safely stopped."""
        view = live_snapshot(session, live.world, self._last_shape, stopped=stopped)
        self._snap_seq += 1
        with self._snap_lock:
            self._unread = (self._snap_seq, self._status_fields(), view)
        planner, run = session.planner, session.planner.current
        key = (planner.held, run.id if run is not None else 0, self._status)
        if key != self._wake_key:
            self._wake_key = key
            self._wake()
