"""The panel's sessions: one at a time, each on its own thread, each on a clock made for it.

`SessionRunner` starts, stops and restarts the sessions of one `SessionSpec` and publishes
each tick's state; it is safe to call from any thread. Every change to a running session
goes through ``Session.call_soon`` (it runs in the loop's own thread at the next tick).
`PanelTime` holds the speed and pause the page chose and makes each session's clock with
a clock factory (tests give one on a `ManualTime` and step it instead of sleeping).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from yolo_robot.body.base import Body
from yolo_robot.body.sim import SimBody, SimWorld
from yolo_robot.clock import AdjustableClock, Clock, ManualTime, RealClock
from yolo_robot.errors import PanelError
from yolo_robot.events import EndReason
from yolo_robot.launch import SessionSpec, SessionThread, build_session
from yolo_robot.planner import Decision
from yolo_robot.session import Session
from yolo_robot.web.archive import Kept, SessionArchive
from yolo_robot.web.hand import SimulatedHand
from yolo_robot.web.publisher import SnapshotPublisher
from yolo_robot.web.snapshot import PanelStatus, Snapshot, live_snapshot

__all__ = ["SPEEDS", "ClockFactory", "LiveSession", "PanelTime", "SessionRunner"]

#: Makes each session's clock from the panel's speed and pause when it starts.
ClockFactory = Callable[[float, bool], Clock]
#: Time speeds the page may choose (a simulated body only).
SPEEDS: tuple[float, ...] = (1.0, 2.0, 10.0)


class PanelTime:
    """The speed and pause the page chose, and the clock each session gets from them.

    ``factory`` (None: an `AdjustableClock` on ``wall`` where time may be adjusted, else
    the real clock) is called with the speed and pause when a session starts.
    """

    def __init__(
        self, adjustable: bool, factory: ClockFactory | None = None, wall: ManualTime | None = None
    ) -> None:
        #: Speed and pause only make sense where no real wheels turn.
        self.adjustable = adjustable
        self.wall = wall
        self.speed = 1.0
        self.paused = False
        self._factory = factory or self._default

    def _default(self, speed: float, paused: bool) -> Clock:
        if self.adjustable:
            return AdjustableClock(speed, paused=paused, wall=self.wall)
        return RealClock()

    def make(self) -> Clock:
        return self._factory(self.speed, self.paused)

    def _check(self) -> None:
        if not self.adjustable:
            raise PanelError("time speed and pause are only for the simulator")

    def set_speed(self, speed: float, clock: Clock | None) -> None:
        """The next sessions' speed, and the running one's (``clock``) at once."""
        if speed not in SPEEDS:
            raise PanelError(f"speed must be one of {', '.join(f'{s:g}' for s in SPEEDS)}")
        self._check()
        self.speed = float(speed)
        if isinstance(clock, AdjustableClock):
            clock.set_speed(speed)

    def set_paused(self, paused: bool, clock: Clock | None) -> None:
        self._check()
        self.paused = paused
        if isinstance(clock, AdjustableClock):
            if paused:
                clock.pause()
            else:
                clock.resume()


@dataclass(frozen=True)
class LiveSession:
    """One session and what belongs to it."""

    session: Session
    clock: Clock
    world: SimWorld | None
    thread: SessionThread
    generation: int
    #: The page's hand on this session's robot: whether it holds it lives there.
    hand: SimulatedHand


class SessionRunner:
    """Runs ``spec``'s sessions one at a time and publishes their states to ``publisher``.

    ``spec`` is what the next session is made of (its character and study codes too:
    `reconfigure` changes them); the body comes from ``make_body`` (None: the simulator
    `build_session` makes, so the session re-runs from its log). ``simulated`` says whether
    the page shows the mat; ``session_nice`` is each session thread's nice value.
    """

    def __init__(
        self,
        spec: SessionSpec,
        publisher: SnapshotPublisher,
        time: PanelTime,
        archive: SessionArchive,
        *,
        make_body: Callable[[], Body] | None = None,
        simulated: bool = True,
        session_nice: int | None = None,
    ) -> None:
        self.spec = spec
        self.publisher = publisher
        self.time = time
        self.archive = archive
        self.simulated = simulated
        self.session_nice = session_nice
        self._make_body = make_body
        #: Bumped when what the page draws its controls from changes (`reconfigure`).
        self.config_version = 1
        self._lock = threading.RLock()
        self._start_lock = threading.Lock()
        #: Guards ``_stop_epoch`` and the hand-over of ``_live`` to a new session, and
        #: nothing slow: ``stop()`` takes only this lock, so it never waits for a restart.
        #: Re-entrant: a signal handler in the main thread may call ``stop()`` while the
        #: main thread is inside it (the HTTP STOP runs in the event loop's thread).
        self._stop_lock = threading.RLock()
        #: Bumped by every ``stop()``: a start that began before the latest stop is void.
        self._stop_epoch = 0
        self._stop_reason: str = EndReason.PANEL_STOP
        self._live: LiveSession | None = None
        self._generation = 0
        self._status = "stopped"
        self._end_reason = ""
        self._status_cache: tuple[tuple[Any, ...], PanelStatus] = ((), PanelStatus())
        self.publish()

    @property
    def live(self) -> LiveSession | None:
        """The session of the latest start (running or ended); None before the first, while
        a restart hands over, and after a start a STOP voided."""
        return self._live

    def reconfigure(self, **changes: Any) -> None:
        """Change fields of the spec (``character``, ``study``) for the next sessions."""
        with self._lock:
            self.spec = replace(self.spec, **changes)
            self.config_version += 1

    def bump_config(self) -> None:
        """Something the page lists changed outside the spec (the characters folder)."""
        with self._lock:
            self.config_version += 1

    # -- sessions ---------------------------------------------------------------------------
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
                    # A stop came during the restart: no new session; the page shows it.
                    self._status, self._end_reason = "ended", self._stop_reason
                    self.publish()
                    self.publisher.wake()
                return
            # Made outside the data lock: opening a robot may take a while, and the page's
            # event loop takes that lock (a STOP over HTTP must be answered meanwhile).
            body = self._make_body() if self._make_body is not None else None
            with self._lock:
                self._begin(epoch, body)

    def _begin(self, epoch: int, body: Body | None) -> None:
        self._generation += 1
        clock = self.time.make()
        # the panel's own settings when this session started (speed and pause change time)
        panel = {
            "speed": self.time.speed,
            "paused": self.time.paused,
            "adjustable_time": self.time.adjustable,
            "simulated": self.simulated,
        }
        kept = Kept(self.spec.character.name)
        session = build_session(
            replace(
                self.spec,
                body=body,
                clock=clock,
                metadata={**self.spec.metadata, "panel": panel},
                log_listeners=(kept.see, self.publisher.record),
                tick_listeners=(self._on_tick,),
            )
        )
        kept.session = session
        world = session.body.world if isinstance(session.body, SimBody) else None
        self.publisher.new_session()
        self.archive.keep(kept)
        thread = SessionThread(
            session, on_end=lambda reason: self._ended(session, reason), nice=self.session_nice
        )
        hand = SimulatedHand(session, world, lambda: thread.alive)
        live = LiveSession(session, clock, world, thread, self._generation, hand)
        with self._stop_lock:
            # Checked and handed over in one step with stop()'s bump-and-read: either the
            # stop sees this session (and ends it), or this sees the stop.
            stopped_meanwhile = self._stop_epoch != epoch
            self._live = live
        if stopped_meanwhile:
            session.request_stop(self._stop_reason)
        self._status, self._end_reason = "running", ""
        self.publish()
        thread.start()

    def _ended(self, session: Session, reason: str) -> None:
        """In the session thread, after the session ended: the page shows why."""
        with self._lock:
            live = self._live
            if live is not None and live.session is session:
                self._status, self._end_reason = "ended", reason
                self.publish(stopped=True)

    def stop(self, reason: str = EndReason.PANEL_STOP) -> None:
        """Stop the wheels and end the session now; safe to call at any time, repeatedly.

        Also voids every start in progress (see ``start``), so a STOP is never lost in a
        restart; never waits for a session thread.
        """
        with self._stop_lock:
            self._stop_epoch += 1
            self._stop_reason = reason
            live = self._live
        if live is not None:
            self._end(live, reason, wait=False)

    @staticmethod
    def _end(live: LiveSession, reason: str, *, wait: bool) -> None:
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
        return True if live is None else live.thread.join(timeout)

    # -- time -------------------------------------------------------------------------------
    def set_speed(self, speed: float) -> None:
        with self._lock:
            self.time.set_speed(speed, self._clock())
            self._republish()

    def set_paused(self, paused: bool) -> None:
        with self._lock:
            self.time.set_paused(paused, self._clock())
            self._republish()

    def _republish(self) -> None:
        """Publish a change of time (under ``_lock``, so never between a session's end and
        its "ended" state): an ended session's body is stopped, and the page must show it
        so, never its last wheel command or hand again."""
        self.publish(stopped=self._status == "ended")

    def _clock(self) -> Clock | None:
        live = self._live
        return live.clock if live is not None else None

    # -- publication ------------------------------------------------------------------------
    def status(self) -> PanelStatus:
        """The panel's status now: the same object for as long as nothing in it changes,
        so a tick that changes none of it builds none (the loop publishes 50 a second)."""
        key = (
            self._status,
            self._end_reason,
            self.time.speed,
            self.time.paused,
            self.spec.character.name,
            self._generation,
            self.config_version,
        )
        cached = self._status_cache
        if cached[0] != key:
            # one reference assignment: a tick and a command never see a key and a status
            # that do not belong together
            cached = self._status_cache = (key, PanelStatus(*key))
        return cached[1]

    def publish(self, *, stopped: bool = False) -> None:
        """Publish the state now; ``stopped``: the body has been safely stopped."""
        live = self._live
        if live is None:
            view = Snapshot(
                robot=(0.0, 0.0) if self.simulated else None,
                time_left=self.spec.character.creativity.total_seconds,
            )
        else:
            view = live_snapshot(
                live.session, live.world, self.publisher.last_shape, stopped=stopped
            )
        self.publisher.publish(self.status(), view)

    def _on_tick(self, session: Session, decision: Decision) -> None:
        live = self._live
        if live is not None and live.session is session:
            self.publish()
