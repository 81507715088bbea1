"""What happens in a session, as data: the event types of the log and the ``Event`` record.

One list of event types (`EventType`) serves the planner and the session that emit
them, the log that writes them, the hooks that react to them, the web panel that streams
them and the research tools that read logs back. Its values are the log schema's ``type``
strings (docs/log-schema.md), so ``EventType.TOUCH_START == "touch_start"`` and a record
read back from a file compares equal to the enum member.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from yolo_robot.behaviors.base import Behavior

__all__ = ["FAULT_TYPES", "Event", "EventType"]


class EventType(StrEnum):
    """The ``type`` of a session-log event (the log schema spells them, so do these)."""

    SESSION_START = "session_start"
    SYNC = "sync"
    TOUCH_START = "touch_start"
    TOUCH_END = "touch_end"
    SHAPE = "shape"
    PHASE = "phase"
    BEHAVIOR_START = "behavior_start"
    BEHAVIOR_END = "behavior_end"
    STORY_END = "story_end"
    SESSION_END = "session_end"
    ERROR = "error"
    #: Raw movement: a touch's sensor counts or a behaviour's wheel commands.
    PATH = "path"
    #: Faults of the robot (docs/log-schema.md): the optical sensor lost (unplugged, or
    #: not found at the start) and back, reports the kernel dropped (SYN_DROPPED), control
    #: ticks late past a threshold (a stall when very late), a light or wheel driver error.
    SENSOR_LOST = "sensor_lost"
    SENSOR_BACK = "sensor_back"
    SENSOR_DROPPED = "sensor_dropped"
    LATE_TICKS = "late_ticks"
    DEVICE_ERROR = "device_error"


#: The event types that are faults of the robot, not of the child's play (the report, ELAN
#: and BORIS show them on a tier of their own).
FAULT_TYPES: frozenset[EventType] = frozenset(
    {
        EventType.SENSOR_LOST,
        EventType.SENSOR_BACK,
        EventType.SENSOR_DROPPED,
        EventType.LATE_TICKS,
        EventType.DEVICE_ERROR,
    }
)


@dataclass(frozen=True, slots=True)
class Event:
    """One thing that happened, at session time ``t``, with its fields (the log schema)."""

    t: float
    type: EventType
    fields: dict[str, Any] = field(default_factory=dict)
    #: The event this one reacts to; the log writes its sequence number as ``cause``.
    cause: Event | None = field(default=None, compare=False, repr=False)
    #: For ``behavior_start``: the behaviour itself (for hooks; not logged).
    behavior: Behavior | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {"t": round(self.t, 6), "type": str(self.type), **self.fields}
