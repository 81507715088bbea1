"""The page's view of a session at one moment, built by one pure function.

A `Snapshot` holds every field of the panel's state frame except the panel's own
status (`PanelStatus`: running / ended, speed, generation…); a `PanelState` is both,
numbered: the typed snapshot every panel publishes. Their ``to_json`` methods are the only
place those fields are spelled, and `live_snapshot` the only place that reads a running
session for them. The idle panel, the live session and a replayed log all make a
``Snapshot``, so the page sees the same fields whatever it watches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

from yolo_robot.color import OFF, LightState
from yolo_robot.events import Key
from yolo_robot.log import format_event
from yolo_robot.vocab import Phase, Shape
from yolo_robot.wording import words

if TYPE_CHECKING:
    from yolo_robot.body.sim import SimWorld
    from yolo_robot.session import Session

__all__ = [
    "PanelState",
    "PanelStatus",
    "Snapshot",
    "live_snapshot",
    "page_event",
    "seconds_or_none",
    "trail_points",
]


def page_event(record: dict[str, Any]) -> dict[str, Any]:
    """A log record as the page gets it (live or replayed): the record, its log line
    (``text``, the researcher view) and its plain line for families (``words``: ``None``
    for records families should not see). The log file itself is unchanged.

    Args:
        record: one log record, as `yolo_robot.log` writes it.
    """
    return {**record, "text": format_event(record), "words": words(record)}


def seconds_or_none(value: float) -> float | None:
    """A duration for JSON: ``None`` for forever.

    Args:
        value: seconds, or ``math.inf``.
    """
    return round(value, 3) if math.isfinite(value) else None


@dataclass(frozen=True)
class Snapshot:
    """What the page shows: session time, touch, lights, robot, wheels, story, behaviour.

    Attributes:
        t: session time (s).
        ticks: ticks run so far.
        held: whether the robot perceives a hand on it (the planner's view).
        light: what the lights show now.
        robot: where the simulated robot is (metres); None for a real robot or a replay.
        trail_len: how many points its path holds.
        wheels: the three wheels' signed duty cycles.
        touched: the touch sensor's reading.
        motion: the optical sensor's last counts (dx, dy).
        phase: the story's phase (a `vocab.Phase` value).
        story_time: seconds since the story began.
        time_left: seconds until the story's end.
        behavior: the behaviour playing (its role, name and why), or None.
        shape: the last shape recognised and its confidence, or None.
        extra: fields a kind of panel adds (a replay's position, say).
    """

    t: float = 0.0
    ticks: int = 0
    held: bool = False
    light: LightState = OFF
    robot: tuple[float, float] | None = None
    trail_len: int = 0
    wheels: tuple[float, float, float] = (0.0, 0.0, 0.0)
    touched: bool = False
    motion: tuple[int, int] = (0, 0)
    phase: str = Phase.NONE.value
    story_time: float = 0.0
    time_left: float = 0.0
    behavior: dict[str, Any] | None = None
    shape: dict[str, Any] | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The fields of the page's state frame (rounded as the page shows them)."""
        return {
            "t": round(self.t, 4),
            "ticks": self.ticks,
            "held": self.held,
            "light": self.light.as_json(),
            "robot": None
            if self.robot is None
            else {"x": round(self.robot[0], 4), "y": round(self.robot[1], 4)},
            "trail_len": self.trail_len,
            "wheels": [round(d, 3) for d in self.wheels],
            "sensors": {"touched": self.touched, "motion": list(self.motion)},
            "phase": self.phase,
            "story_time": round(self.story_time, 3),
            "time_left": round(max(0.0, self.time_left), 3),
            "behavior": self.behavior,
            "shape": self.shape,
            **self.extra,
        }


@dataclass(frozen=True)
class PanelStatus:
    """The panel's own part of a state frame: what runs, why it ended, its time and version.

    Attributes:
        status: "running", "ended" or "stopped".
        end_reason: why the last session ended (an `events.EndReason` value), or "".
        speed: how many session seconds pass per wall second.
        paused: whether session time stands still.
        character: the name of the character playing.
        generation: bumped by every session (and replay) the panel starts: the page
            clears its mat.
        config_version: bumped when what the page draws its controls from changes
            (character, study codes).
    """

    status: str = "stopped"
    end_reason: str = ""
    speed: float = 1.0
    paused: bool = False
    character: str = ""
    generation: int = 0
    config_version: int = 1

    @property
    def running(self) -> bool:
        return self.status == "running"

    @cached_property
    def json(self) -> dict[str, Any]:
        """Its fields for the page (spelled once: a status lasts many ticks)."""
        return {
            "status": self.status,
            "end_reason": self.end_reason,
            "speed": self.speed,
            "paused": self.paused,
            "character": self.character,
            "generation": self.generation,
            "config_version": self.config_version,
        }


@dataclass(frozen=True)
class PanelState:
    """The typed snapshot: one numbered state of a panel, as it was published.

    Consumers in Python (the hub's robot agent) read its fields; the page gets
    `to_json`, spelled once per state and only when someone reads it (at 50 Hz with
    nobody watching, building a JSON frame each tick was half of a tick's CPU).

    Attributes:
        seq: the state's number: it grows by one with each state published.
        status: the panel's own part.
        view: the session's part.
    """

    seq: int
    status: PanelStatus
    view: Snapshot

    @cached_property
    def json(self) -> dict[str, Any]:
        """The state frame's fields (a dict nobody mutates: every reader shares it)."""
        return {"seq": self.seq, **self.status.json, **self.view.to_json()}


def trail_points(world: SimWorld, index: int, limit: int) -> list[list[float]]:
    """The simulated robot's path from ``index`` on, each ``[x, y, t, by_hand]``: metres,
    session seconds (the page fades old points), and 1 where the child's hand moved it,
    0 where its wheels drove it.

    Args:
        world: the simulated world whose robot moved.
        index: the first point wanted (the page asks from the last one it has).
        limit: at most this many points.
    """
    trail = world.trail[index : index + limit]
    hands = world.trail_by_hand[index : index + limit]
    return [
        [round(x, 4), round(y, 4), round(t, 3), int(hand)]
        for (t, x, y), hand in zip(trail, hands, strict=False)
    ]


def live_snapshot(
    session: Session,
    world: SimWorld | None,
    last_shape: dict[str, Any] | None,
    *,
    stopped: bool = False,
) -> Snapshot:
    """What a running session shows now.

    Args:
        session: the running session.
        world: its simulated world, or None for a real robot.
        last_shape: the latest ``shape`` event (it carries the confidence the planner
            does not keep), or None.
        stopped: its body has been safely stopped.
    """
    planner = session.planner
    now = session.now
    run = planner.current
    story = planner.story_time(now)
    shape: dict[str, Any] | None = None
    if planner.shape is not Shape.NONE:
        shape = {"shape": planner.shape.value, Key.CONFIDENCE.value: None}
        if last_shape is not None and last_shape["shape"] == planner.shape.value:
            shape = dict(last_shape)
    wheels = session.wheels.signed()
    return Snapshot(
        t=now,
        ticks=session.ticks,
        held=planner.held and not stopped,  # a stopped robot is let go, whoever held it
        light=planner.light,
        robot=None if world is None else (world.x, world.y),
        trail_len=0 if world is None else len(world.trail),
        wheels=(0.0, 0.0, 0.0) if stopped else (wheels[0], wheels[1], wheels[2]),
        touched=session.sensors.touched,
        motion=session.sensors.motion,
        phase=planner.phase.value,
        story_time=story,
        time_left=session.character.creativity.total_seconds - story,
        behavior=None
        if run is None
        else {
            "id": run.id,
            "name": run.behavior.name,
            "role": run.role.value,
            "elapsed": round(run.elapsed(now), 3),
            "seconds": seconds_or_none(run.behavior.total_duration),
            "info": dict(run.info),
        },
        shape=shape,
    )
