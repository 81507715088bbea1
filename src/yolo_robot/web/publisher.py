"""What a panel shows, published for any number of readers that may come and go.

The writer (a session's loop, a replay's thread, a page's command) publishes a whole
`PanelState` by one reference assignment, so a reader never waits for the writer and a
slow or gone reader can only miss states, never stall the robot. The page's events are
numbered here, across sessions (the log's own ``seq`` starts again with each session),
and the readers that must react at once (the page's senders, the hub's agent) are woken
when the touch, the behaviour or the status changes.
"""

from __future__ import annotations

import contextlib
import threading
from collections import deque
from collections.abc import Callable
from typing import Any

from yolo_robot.events import EventType, Key
from yolo_robot.web.snapshot import PanelState, PanelStatus, Snapshot, page_event

__all__ = ["EVENT_BACKLOG", "Published", "SnapshotPublisher"]

#: How many recent events a newly connected page gets, and how many are kept at most.
EVENT_BACKLOG = 2000


class SnapshotPublisher:
    """The latest state, the recent events and who to wake: one per panel."""

    def __init__(self) -> None:
        #: Called (from the writer's thread) when something a person reacts to changes: a
        #: touch, a new behaviour, the status. They must only schedule work elsewhere and
        #: return at once (the app wakes its senders with them).
        self.wakers: list[Callable[[], None]] = []
        #: Called (from the session thread) with every log record as it is written, after
        #: the page's own copy: the hub's robot client journals and sends them from here.
        #: They must return at once and never raise.
        self.event_listeners: list[Callable[[dict[str, Any]], None]] = []
        #: The latest ``shape`` event (it carries the confidence the planner does not keep).
        self.last_shape: dict[str, Any] | None = None
        self._lock = threading.Lock()
        self._state = PanelState(0, PanelStatus(), Snapshot())
        self._wake_key: tuple[bool, Any, str] = (False, 0, "")
        self._events: deque[tuple[int, dict[str, Any]]] = deque(maxlen=EVENT_BACKLOG)
        self._event_seq = 0

    # -- states -----------------------------------------------------------------------------
    def publish(self, status: PanelStatus, view: Snapshot) -> None:
        """Publish the next state; wake the readers if the touch, behaviour or status moved."""
        with self._lock:  # a tick and a page's command may publish at the same moment
            self._state = PanelState(self._state.seq + 1, status, view)
        behavior = view.behavior
        key = (view.held, behavior.get("id") if behavior else 0, status.status)
        if key != self._wake_key:
            self._wake_key = key
            self.wake()

    def state(self) -> PanelState:
        """The latest published state (never changed after publication)."""
        return self._state

    def snapshot(self) -> dict[str, Any]:
        """The latest state as the page gets it."""
        return self._state.json

    @property
    def seq(self) -> int:
        return self._state.seq

    def wake(self) -> None:
        for waker in list(self.wakers):
            with contextlib.suppress(Exception):  # a gone page must never hurt the loop
                waker()

    # -- events -----------------------------------------------------------------------------
    def record(self, record: dict[str, Any]) -> None:
        """A session's log listener: the page's copy of the record, then the listeners'."""
        if record.get("type") == EventType.SHAPE:
            self.last_shape = {
                "shape": record.get("shape"),
                Key.CONFIDENCE.value: record.get(Key.CONFIDENCE),
                "t": record.get("t"),
                "window": record.get("window"),
                # a held shape in gesture mode: the path so far, shown but not answered
                "provisional": bool(record.get("provisional")),
            }
        self.show(record)
        for listener in list(self.event_listeners):
            with contextlib.suppress(Exception):  # the network side must never hurt the loop
                listener(record)

    def show(self, *records: dict[str, Any]) -> None:
        """Number records for the page's event list (a replay's, already written)."""
        with self._lock:
            for record in records:
                self._event_seq += 1
                self._events.append((self._event_seq, page_event(record)))

    def new_session(self) -> None:
        """A new session (or replay) begins: the page's event list starts empty."""
        with self._lock:
            self._events.clear()
        self.last_shape = None

    @property
    def event_seq(self) -> int:
        return self._event_seq

    def events_since(self, after: int, limit: int = 200) -> tuple[list[dict[str, Any]], int]:
        """Events numbered after ``after`` (oldest first, at most ``limit``), and the number
        of the last one returned (``after`` when none)."""
        with self._lock:
            newer = [(n, e) for n, e in self._events if n > after][:limit]
        return [e for _, e in newer], (newer[-1][0] if newer else after)


class Published:
    """The watched half of a panel (`PanelFeed`), read from its ``publisher``: the live
    controller and a replay share it."""

    publisher: SnapshotPublisher

    @property
    def wakers(self) -> list[Callable[[], None]]:
        return self.publisher.wakers

    @property
    def event_listeners(self) -> list[Callable[[dict[str, Any]], None]]:
        return self.publisher.event_listeners

    @property
    def snapshot_seq(self) -> int:
        return self.publisher.seq

    @property
    def event_seq(self) -> int:
        return self.publisher.event_seq

    def state(self) -> PanelState:
        """The latest published state, typed."""
        return self.publisher.state()

    def snapshot(self) -> dict[str, Any]:
        """The latest published state (a dict that is never mutated after publication)."""
        return self.publisher.snapshot()

    def events_since(self, after: int, limit: int = 200) -> tuple[list[dict[str, Any]], int]:
        """Log events the panel numbered after ``after`` (across sessions), oldest first."""
        return self.publisher.events_since(after, limit)
