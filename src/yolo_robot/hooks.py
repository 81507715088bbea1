"""Event hooks: run your own code when something happens in a session.

People who run studies with YOLO want to react to the interaction as it happens — mark a
video, ring a bell, count touches — without touching the engine. Register a function for an
event type and the session calls it with a `HookEvent` right after the event is
logged, in the control loop's thread:

    hooks = Hooks()

    @hooks.touch_start
    def mark(event: HookEvent) -> None:
        print("touched at", event.t)

    @hooks.on("phase")
    def phase(event: HookEvent) -> None:
        print("now in", event["phase"])

A hook that raises does not stop the robot: the error is logged as an ``error`` event
(``where = "hook"``) and reported on stderr, and the session goes on. ``Hooks(strict=True)``
re-raises instead (the session then stops safely), which is what tests want.
"""

from __future__ import annotations

import sys
import traceback
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, overload

from yolo_robot.events import Event, EventType

__all__ = ["HOOK_EVENTS", "Hook", "HookEvent", "Hooks"]

#: The event types a hook can be registered for: every type the session log has.
HOOK_EVENTS: tuple[str, ...] = tuple(EventType)


@dataclass(frozen=True)
class HookEvent(Mapping[str, Any]):
    """One event as a hook sees it: its type, session time and logged fields.

    It reads like the log record (``event["phase"]``); ``session`` is the running
    `Session`, and for ``behavior_start`` ``behavior`` is the
    behaviour object that started (``None`` otherwise).

    Args:
        type: the event type's log name (``touch_start``, ``shape``, ...).
        t: session time of the event, in seconds.
        fields: the fields the log records for it.
        session: the running `Session` (None when dispatched without one).
        behavior: for ``behavior_start``, the behaviour object that started.
    """

    type: str
    t: float
    fields: Mapping[str, Any]
    session: Any = None
    behavior: Any = None

    def __getitem__(self, key: str) -> Any:
        return self.fields[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.fields)

    def __len__(self) -> int:
        return len(self.fields)


Hook = Callable[[HookEvent], None]


@dataclass
class Hooks:
    """A registry of functions to call on session events.

    Args:
        strict: let an exception of a hook end the session (a test wants that) instead of logging it
            as an ``error`` event and going on.
    """

    strict: bool = False
    _hooks: dict[EventType, list[Hook]] = field(default_factory=dict)

    @overload
    def on(self, event_type: str) -> Callable[[Hook], Hook]: ...
    @overload
    def on(self, event_type: str, fn: Hook) -> Hook: ...

    def on(self, event_type: str, fn: Hook | None = None) -> Hook | Callable[[Hook], Hook]:
        """Register ``fn`` for ``event_type`` (an `EventType` or its log name);
        without ``fn``, return a decorator.

        Args:
            event_type: an `EventType` or its log name.
            fn: the hook; without it, ``on`` returns a decorator.
        """
        if event_type not in HOOK_EVENTS:
            raise ValueError(f"{event_type!r} is not one of {', '.join(HOOK_EVENTS)}")
        kind = EventType(event_type)
        if fn is None:
            return lambda f: self._add(kind, f)
        return self._add(kind, fn)

    def _add(self, event_type: EventType, fn: Hook) -> Hook:
        self._hooks.setdefault(event_type, []).append(fn)
        return fn

    # Named decorators for the events study scripts use most (they read well in a script).
    def touch_start(self, fn: Hook) -> Hook:
        """Call ``fn`` when the child starts holding the robot.

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.TOUCH_START, fn)

    def touch_end(self, fn: Hook) -> Hook:
        """Call ``fn`` when the child lets go (``event["duration"]`` in seconds).

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.TOUCH_END, fn)

    def shape_recognised(self, fn: Hook) -> Hook:
        """Call ``fn`` when a shape is recognised (``event["shape"]``, ``["confidence"]``).

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.SHAPE, fn)

    def phase_change(self, fn: Hook) -> Hook:
        """Call ``fn`` when the story enters a phase (``event["phase"]``).

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.PHASE, fn)

    def behavior_start(self, fn: Hook) -> Hook:
        """Call ``fn`` when a behaviour starts (``event["role"]``, ``event.behavior``).

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.BEHAVIOR_START, fn)

    def behavior_end(self, fn: Hook) -> Hook:
        """Call ``fn`` when a behaviour ends (``event["outcome"]``: completed/interrupted).

        Args:
            fn: the hook: called with the `HookEvent`; what it returns is ignored.
        """
        return self._add(EventType.BEHAVIOR_END, fn)

    def __bool__(self) -> bool:
        return any(self._hooks.values())

    def dispatch(self, event: Event, session: Any = None) -> list[Event]:
        """Call the hooks of ``event``; return ``error`` events for hooks that raised.

        Args:
            event: the session's event, as it is logged.
            session: the running session, handed to each hook as ``event.session``.
        """
        hooks = self._hooks.get(event.type)
        if not hooks:
            return []
        hook_event = HookEvent(event.type, event.t, dict(event.fields), session, event.behavior)
        errors: list[Event] = []
        for fn in list(hooks):
            try:
                fn(hook_event)
            except Exception as exc:
                if self.strict:
                    raise
                name = getattr(fn, "__qualname__", repr(fn))
                print(f"yolo-robot: hook {name} failed on {event.type}:", file=sys.stderr)
                traceback.print_exc(file=sys.stderr)
                errors.append(
                    Event(
                        event.t,
                        EventType.ERROR,
                        {"where": "hook", "hook": name, "message": repr(exc)},
                    )
                )
        return errors
