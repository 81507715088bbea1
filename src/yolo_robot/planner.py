"""The interaction state machine of spec §5: which behaviour runs, and why.

The planner is pure and deterministic: given the session time, the sensor readings of the
tick and its random generator, it decides what runs and reports every decision as an
``Event``. It fixes the published version's defects (spec §10): the hello plays fully
before the first response, a light behaviour starts from what the lights show when it
starts, a touch stops the wheels in the same tick, and each touch records its own path.

Where the spec is silent it decides so: a touch that interrupts the hello keeps the first
touch's response pending (it plays once the robot is free, so no long touch goes
unanswered, and responses never stack); a touch during the goodbye interrupts it like any
behaviour, and the goodbye starts again at the release, so the story never ends in a
child's hands.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from yolo_robot.behaviors import STILL, Behavior, Motion, StartContext
from yolo_robot.characters.model import Character
from yolo_robot.color import OFF, LightState
from yolo_robot.errors import CharacterError
from yolo_robot.events import (
    EndReason,
    Event,
    EventType,
    Key,
    Outcome,
    SocialReason,
    Trigger,
    Window,
    shape_fields,
)
from yolo_robot.shapes.base import Point, Recognition, Recognizer
from yolo_robot.vocab import Phase, RecognitionMode, Role, Shape, Technique

__all__ = [
    "ActiveBehavior",
    "Decision",
    "GestureLimits",
    "Planner",
    "Sensors",
]

#: Seconds of motion in one recognition window while the robot is held (spec §5).
WINDOW_SECONDS = 3.0
#: Fewer distinct positions than this is too little motion to classify.
MIN_WINDOW_POINTS = 8


@dataclass(frozen=True, slots=True)
class GestureLimits:
    """When a gesture is answered "none" rather than guessed (calibrated in docs/shapes.md).

    A touch whose path has fewer than ``min_points`` positions, spans less than
    ``min_extent`` sensor counts, or whose best class has less than ``min_confidence``, is
    no shape: the robot answers as it does when the child made none.
    """

    min_points: int = 12
    min_extent: float = 100.0
    min_confidence: float = 0.5
    #: Only the last this many seconds of a very long touch make the gesture.
    seconds: float = 12.0


def judge_gesture(
    points: Sequence[Point],
    recognise: Callable[[Sequence[Point]], Recognition | None],
    limits: GestureLimits,
) -> tuple[Recognition, str] | None:
    """A gesture's answer after the limits, and why it is ``none`` if it is.

    One function for the planner and for re-classifying logged gestures, so a re-run of
    the recogniser on a log answers as the robot did. ``None`` when ``recognise`` failed.
    """
    if len(points) < limits.min_points:
        return Recognition(Shape.NONE, 0.0), "too_short"
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    if max(max(xs) - min(xs), max(ys) - min(ys)) < limits.min_extent:
        return Recognition(Shape.NONE, 0.0), "too_small"
    result = recognise(points)
    if result is None:
        return None
    if result.shape is Shape.NONE or result.confidence < limits.min_confidence:
        return Recognition(Shape.NONE, result.confidence), "unsure"
    return result, ""


@dataclass(frozen=True, slots=True)
class Sensors:
    """What the body reported in one tick."""

    touched: bool = False
    motion: tuple[int, int] = (0, 0)


@dataclass
class ActiveBehavior:
    """A behaviour that has started: when, why, and from what the lights showed."""

    id: int
    behavior: Behavior
    role: Role
    started: float
    ctx: StartContext
    info: dict[str, Any] = field(default_factory=dict)

    def elapsed(self, now: float) -> float:
        return now - self.started

    def is_over(self, now: float) -> bool:
        return self.behavior.is_over(self.elapsed(now))


@dataclass(frozen=True, slots=True)
class Decision:
    """What the body should show after one tick, and the events of that tick."""

    light: LightState
    motion: Motion
    events: tuple[Event, ...]
    ended: bool = False


class Planner:
    """Runs one character through one story; call ``tick`` once per control tick."""

    def __init__(
        self,
        character: Character,
        recognizer: Recognizer | None = None,
        rng: random.Random | None = None,
        *,
        window_seconds: float = WINDOW_SECONDS,
        sync: Behavior | None = None,
        recognition: RecognitionMode | None = None,
        gesture_limits: GestureLimits | None = None,
    ) -> None:
        unplayable = character.problems()
        if unplayable:
            raise CharacterError(character.source or character.name, unplayable)
        self.character = character
        self.recognizer = recognizer
        self.rng = rng or random.Random(0)
        self.window_seconds = window_seconds
        mode = character.general.recognition if recognition is None else recognition
        self.recognition = RecognitionMode.parse(mode)
        self.gesture_limits = gesture_limits or GestureLimits()
        self.current: ActiveBehavior | None = None
        self.light: LightState = OFF
        self.shape: Shape = Shape.NONE
        self.phase: Phase = Phase.NONE
        self.held = False
        self.story_start: float | None = None
        self.ending = False
        self.ended = False
        self.end_reason = ""
        self._touch_start = 0.0
        self._pos = (0, 0)
        self._window: list[Point] = []
        self._window_start = 0.0
        self._touch_path: list[Point] = []
        #: Session time of each point of ``_touch_path`` (to keep a long touch's last part).
        self._touch_times: list[float] = []
        #: The ``shape`` event the current ``shape`` came from (the creativity's cause).
        self._shape_ev: Event | None = None
        self.last_path: tuple[Point, ...] = ()
        self._pending_response = False
        self._attention_since = 0.0
        self._next_id = 1
        self._events: list[Event] = []
        # Study mode: a light pattern to align the log with a video, played before the
        # first touch and after the goodbye (``sync`` events carry the flash times).
        self.sync = sync
        self._sync_start_due = sync is not None and not sync.is_empty
        self._sync_end_due = self._sync_start_due
        # What each kind of start reacts to (its ``cause``), for response latencies.
        self._touch_start_ev: Event | None = None
        self._touch_end_ev: Event | None = None
        self._response_cause: Event | None = None
        self._attention_cause: Event | None = None
        self._last_end_ev: Event | None = None
        self._story_end_ev: Event | None = None

    # -- the tick -------------------------------------------------------------------------
    def tick(self, now: float, sensors: Sensors) -> Decision:
        if not self.ended:
            self._finish_if_over(now)
            if self._sync_start_due:
                self._sync_start_due = False
                self._play_sync(now, "start")
            self._touch(now, sensors)
            self._story(now)
            self._schedule(now)
        motion = self._sample(now)
        if self.held or self.ended:
            motion = STILL
        events: tuple[Event, ...] = ()
        if self._events:  # most ticks have none: no new list then
            events, self._events = tuple(self._events), []
        return Decision(self.light, motion, events, self.ended)

    def _emit(self, now: float, type_: EventType, **fields: Any) -> Event:
        event = Event(now, type_, fields)
        self._events.append(event)
        return event

    def _play_sync(self, now: float, which: str) -> None:
        """Flash the sync pattern; the ``sync`` event lists each flash's on/off times."""
        assert self.sync is not None
        flashes = getattr(self.sync, "flashes", ())
        ev = self._emit(
            now,
            EventType.SYNC,
            which=which,
            name=self.sync.name,
            flashes=[[round(now + a, 6), round(now + b, 6)] for a, b in flashes],
        )
        trigger = Trigger.SYNC_START if which == "start" else Trigger.SYNC_END
        self._start(now, self.sync, Role.SYNC, cause=ev, trigger=trigger)

    # -- behaviours -----------------------------------------------------------------------
    def _start(
        self,
        now: float,
        behavior: Behavior,
        role: Role,
        cause: Event | None = None,
        **info: Any,
    ) -> Event | None:
        if behavior.is_empty:
            return None
        ctx = StartContext(light=self.light, path=self.last_path)
        run = ActiveBehavior(self._next_id, behavior, role, now, ctx, info)
        self._next_id += 1
        self.current = run
        event = Event(
            now,
            EventType.BEHAVIOR_START,
            {
                "name": behavior.name,
                "role": role.value,
                "id": run.id,
                **info,
                "parts": [p.describe() for p in behavior.parts],
            },
            cause=cause,
            behavior=behavior,
        )
        self._events.append(event)
        return event

    def _end(self, now: float, outcome: Outcome) -> None:
        run = self.current
        if run is None:
            return
        out = run.behavior.end_output(run.elapsed(now), run.ctx)
        if out.light is not None:
            self.light = out.light
        self.current = None
        self._last_end_ev = self._emit(
            now,
            EventType.BEHAVIOR_END,
            name=run.behavior.name,
            role=run.role.value,
            id=run.id,
            outcome=outcome,
        )

    def _finish_if_over(self, now: float) -> None:
        run = self.current
        if run is not None and run.behavior.is_over(now - run.started):  # run.is_over, inline
            self._end(now, Outcome.COMPLETED)

    def _sample(self, now: float) -> Motion:
        run = self.current
        if run is None:
            return STILL
        out = run.behavior.sample(now - run.started, run.ctx)  # every tick: elapsed, inline
        if out.light is not None:
            self.light = out.light
        return out.motion

    def play(self, now: float, behavior: Behavior, role: Role = Role.MANUAL) -> None:
        """Start a behaviour now (a Wizard-of-Oz trigger), interrupting what runs.

        Its events come with the next ``tick``'s decision.
        """
        if self.ended:
            return
        self._end(now, Outcome.INTERRUPTED)
        self._start(now, behavior, role, trigger=Trigger.MANUAL)

    def stop(self, now: float, reason: str) -> tuple[Event, ...]:
        """End the story now (STOP, Ctrl-C, a fault): interrupt what runs, lights off."""
        if not self.ended:
            self._end(now, Outcome.INTERRUPTED)
            self.ended = True
            self.end_reason = reason
        self.light = OFF
        events, self._events = tuple(self._events), []
        return events

    # -- touch and shapes ---------------------------------------------------------------
    def _touch(self, now: float, sensors: Sensors) -> None:
        if sensors.touched and not self.held:
            self.held = True
            self._touch_start = now
            self._touch_start_ev = self._emit(now, EventType.TOUCH_START)
            self._pos = (0, 0)
            self._window = [(0.0, 0.0)]
            self._touch_path = [(0.0, 0.0)]
            self._touch_times = [now]
            self._window_start = now
            # A response still pending (a tap during the hello) is kept: responses don't
            # stack, but no long touch goes unanswered.
            self._end(now, Outcome.INTERRUPTED)
            self._start(
                now,
                self.character.general.puppeteer,
                Role.PUPPETEER,
                cause=self._touch_start_ev,
                trigger=Trigger.TOUCH_START,
            )
        elif self.held:
            self._record(now, sensors.motion)
            window_due = now - self._window_start >= self.window_seconds - 1e-9
            if sensors.touched and window_due and not self.ending:
                if self.recognition is RecognitionMode.WINDOWS:
                    self._classify(now, Window.HELD)
                else:
                    self._provisional(now)
                self._window = self._window[-1:]
                self._window_start = now
            if not sensors.touched:
                self._release(now)

    def _record(self, now: float, motion: tuple[int, int]) -> None:
        dx, dy = motion
        if dx == 0 and dy == 0:
            return
        self._pos = (self._pos[0] + dx, self._pos[1] + dy)
        p = (float(self._pos[0]), float(self._pos[1]))
        self._window.append(p)
        self._touch_path.append(p)
        self._touch_times.append(now)

    def _recognise(self, now: float, points: Sequence[Point]) -> Recognition | None:
        """The recogniser's answer, or ``None`` (logged as an ``error``) if it failed."""
        assert self.recognizer is not None
        try:
            result = self.recognizer.classify(points)
            shape = result.shape if isinstance(result, Recognition) else None
            if not isinstance(shape, Shape):
                raise TypeError(f"the recogniser answered {result!r}, not a Recognition")
            return Recognition(shape, float(result.confidence))
        except Exception as exc:  # noqa: BLE001 - a recogniser fault must not stop the robot
            self._emit(now, EventType.ERROR, where="recognizer", message=repr(exc))
            return None

    def _classify(self, now: float, window: str) -> None:
        """The original's windows: each window's shape, when recognised, is the answer."""
        if self.recognizer is None or len(self._window) < MIN_WINDOW_POINTS:
            return
        result = self._recognise(now, self._window)
        if result is not None and result.shape is not Shape.NONE:
            self.shape = result.shape
            self._shape_ev = self._emit(
                now,
                EventType.SHAPE,
                **shape_fields(
                    result.shape.value,
                    result.confidence,
                    window,
                    len(self._window),
                    self._window_start,
                    now,
                ),
            )

    def _gesture(self) -> tuple[list[Point], float]:
        """The touch's path (its last ``GestureLimits.seconds``) and when that part began."""
        since = self._touch_times[-1] - self.gesture_limits.seconds - 1e-9
        first = 0
        while first < len(self._touch_times) - 1 and self._touch_times[first] < since:
            first += 1
        return self._touch_path[first:], max(self._touch_start, self._touch_times[first])

    def _judge(self, now: float, points: Sequence[Point]) -> tuple[Recognition, str] | None:
        """The gesture's recognition after the limits, and why it is ``none`` if it is."""
        return judge_gesture(points, lambda p: self._recognise(now, p), self.gesture_limits)

    def _provisional(self, now: float) -> None:
        """While held: the shape of the path so far, logged (and shown) as provisional."""
        if self.recognizer is None or self.ending:
            return
        points, start = self._gesture()
        judged = self._judge(now, points)
        if judged is None or judged[0].shape is Shape.NONE:
            return
        result, _ = judged
        self._emit(
            now,
            EventType.SHAPE,
            **shape_fields(
                result.shape.value, result.confidence, Window.HELD, len(points), start, now
            ),
            provisional=True,
        )

    def _answer_gesture(self, now: float) -> None:
        """At release: the answer is the whole gesture's shape, or none."""
        if self.recognizer is None:
            return
        points, start = self._gesture()
        judged = self._judge(now, points)
        if judged is None:
            self.shape = Shape.NONE
            self._shape_ev = None
            return
        result, why = judged
        self.shape = result.shape
        self._shape_ev = None
        if len(points) < 2:
            return  # no motion at all (a tap): nothing to say
        fields = shape_fields(
            result.shape.value, result.confidence, Window.GESTURE, len(points), start, now
        )
        if why:
            fields[Key.REASON] = why
        self._shape_ev = Event(now, EventType.SHAPE, fields, cause=self._touch_end_ev)
        self._events.append(self._shape_ev)

    def _release(self, now: float) -> None:
        self.held = False
        duration = now - self._touch_start
        self._touch_end_ev = self._emit(now, EventType.TOUCH_END, duration=round(duration, 6))
        if self.current is not None and self.current.role is Role.PUPPETEER:
            self._end(now, Outcome.INTERRUPTED)
        self.last_path = tuple(self._touch_path)
        self._attention_since = now
        self._attention_cause = self._touch_end_ev
        if self.ending:
            # A touch during the goodbye interrupted it; say goodbye again, from the start.
            self._start(
                now,
                self.character.general.goodbye,
                Role.GOODBYE,
                cause=self._touch_end_ev,
                trigger=Trigger.RELEASE,
            )
            return
        if self.recognition is RecognitionMode.WINDOWS:
            self._classify(now, Window.RELEASE)
        else:
            self._answer_gesture(now)
        if self.story_start is None:
            self.story_start = now
            self._set_phase(now, Phase.RISING_ACTION)
            self._start(
                now,
                self.character.general.hello,
                Role.HELLO,
                cause=self._touch_end_ev,
                trigger=Trigger.FIRST_TOUCH,
            )
        if duration > self.character.general.minimum_touch_seconds:
            self._pending_response = True
            self._response_cause = self._touch_end_ev

    # -- story arc ------------------------------------------------------------------------
    def _set_phase(self, now: float, phase: Phase) -> None:
        self.phase = phase
        self._emit(now, EventType.PHASE, phase=phase.value)

    def story_time(self, now: float) -> float:
        return 0.0 if self.story_start is None else now - self.story_start

    def _story(self, now: float) -> None:
        if self.story_start is None or self.ending:
            return
        phase = self.character.creativity.phase_at(self.story_time(now))
        if phase is None:
            self.ending = True
            self._pending_response = False
            self._story_end_ev = self._emit(
                now, EventType.STORY_END, story_seconds=round(self.story_time(now), 6)
            )
            self._end(now, Outcome.INTERRUPTED)
            self._start(
                now,
                self.character.general.goodbye,
                Role.GOODBYE,
                cause=self._story_end_ev,
                trigger=Trigger.STORY_END,
            )
        elif phase is not self.phase:
            self._set_phase(now, phase)

    # -- what runs next -------------------------------------------------------------------
    def _schedule(self, now: float) -> None:
        if self.ending:
            if self.current is None and not self.held and self._sync_end_due:
                self._sync_end_due = False
                self._play_sync(now, "end")
            if self.current is None and not self.held:
                self.ended = True
                self.end_reason = EndReason.STORY_END
                self.light = OFF
            return
        if self.held or self.story_start is None:
            return
        idle = self.current is None or self.current.role is Role.IDLE
        if self._pending_response and idle:
            self._pending_response = False
            self._respond(now)
            idle = self.current is None or self.current.role is Role.IDLE
        social = self.character.social
        if (
            idle
            and not social.attention.is_empty
            and now - self._attention_since >= social.attention_delay - 1e-9
        ):
            self._end(now, Outcome.INTERRUPTED)
            self._attention_since = now
            self._attention_cause = self._start(
                now,
                social.attention,
                Role.ATTENTION,
                cause=self._attention_cause,
                trigger=Trigger.ATTENTION_TIMER,
            )
        if self.current is None:
            self._start(
                now,
                self.character.general.idle,
                Role.IDLE,
                cause=self._last_end_ev,
                trigger=Trigger.NOTHING_DUE,
            )

    def _respond(self, now: float) -> None:
        social = self.character.social.behaviors
        share = self.character.creativity.creative_share
        answers = self.character.creative_answers(self.phase, self.shape)
        technique = self.character.creativity.phase(self.phase).technique if answers else None
        # The contrast's pick is drawn first, then the share: the original's order of draws.
        pick = 0
        if technique is Technique.CONTRAST:
            pick = self.rng.randrange(len(answers))
        use_social = bool(social)
        # Why a friendly move, if it is one (the page says it in words).
        why = (
            SocialReason.NO_SHAPE
            if self.shape is Shape.NONE
            else SocialReason.CHANCE
            if share == 0
            else SocialReason.NO_ANSWER
        )
        if social and answers:
            # ``< 1 - share``: with the published 0.5 the same draw as the original's 50/50.
            use_social = self.rng.random() < 1.0 - share
            why = SocialReason.CHANCE
        if use_social:
            i = self.rng.randrange(len(social))
            self._end(now, Outcome.INTERRUPTED)
            self._start(
                now,
                social[i],
                Role.SOCIAL,
                cause=self._response_cause,
                trigger=Trigger.TOUCH_END,
                index=i,
                reason=why,
                drawn=self.shape.value,
                creative_share=share,
            )
        elif technique is not None:
            answered, behavior = answers[pick]
            self._end(now, Outcome.INTERRUPTED)
            self._start(
                now,
                behavior,
                Role.CREATIVITY,
                cause=self._shape_ev or self._response_cause,
                trigger=Trigger.TOUCH_END,
                technique=technique.value,
                shape=self.shape.value,
                answered_with=answered.value,
                phase=self.phase.value,
            )
