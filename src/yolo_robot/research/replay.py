"""Replay a recorded session in time: printed in the terminal, or shown in the web panel.

``replay_timed`` yields each event with its session time, waiting (through an injectable
``sleep``) until it is due at the chosen speed. ``ReplayFeed`` gives the panel's view at
any session time (phase, behaviour and why, lights re-sampled from the logged behaviour
parts, touch, shape, events so far); ``yolo_robot.web.replay`` streams it to the page.
"""

from __future__ import annotations

import bisect
import math
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yolo_robot import checks
from yolo_robot.behaviors.base import Behavior, StartContext
from yolo_robot.color import OFF, LightState
from yolo_robot.errors import YoloError
from yolo_robot.events import EventType, Key
from yolo_robot.log import read_log

__all__ = ["ReplayFeed", "behavior_from_parts", "replay", "replay_timed"]


def replay_timed(
    records: Iterable[dict[str, Any]],
    *,
    speed: float = 1.0,
    fast: bool = False,
    sleep: Callable[[float], None] = time.sleep,
    clock: Callable[[], float] = time.monotonic,
) -> Iterator[dict[str, Any]]:
    """Yield events when they are due (session time / speed after the first); at once if fast."""
    speed = checks.replay_speed(speed)  # the one range (an Invalid: a ValueError)
    start: float | None = None
    for r in records:
        t = r.get("t", 0.0)
        t = float(t) if isinstance(t, int | float) else 0.0
        if not fast:
            if start is None:
                start = clock() - t / speed
            delay = start + t / speed - clock()
            if delay > 0:
                sleep(delay)
        yield r


def replay(
    log: Path | Iterable[dict[str, Any]],
    emit: Callable[[dict[str, Any]], None],
    *,
    speed: float = 1.0,
    fast: bool = False,
    sleep: Callable[[float], None] = time.sleep,
) -> int:
    """Send each event of ``log`` to ``emit`` in time; returns how many were replayed."""
    records = read_log(log) if isinstance(log, Path) else log
    n = 0
    for r in replay_timed(records, speed=speed, fast=fast, sleep=sleep):
        emit(r)
        n += 1
    return n


# -- the panel's replay: what the page showed at session time t ----------------------------
_INFO_KEYS = (Key.TRIGGER, Key.TECHNIQUE, Key.SHAPE, Key.ANSWERED_WITH, Key.PHASE, Key.INDEX)


def _num(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    f = float(value)
    return f if math.isfinite(f) else None


def behavior_from_parts(parts: Any) -> Behavior:
    """A logged behaviour rebuilt from its ``parts``: each part of a declared kind (blink,
    move, a plugin's: ``behaviors.schema``) read back through its declaration, and the
    sync flashes. Anything this version cannot rebuild is left out (its light not shown)."""
    from yolo_robot.behaviors import Composed
    from yolo_robot.behaviors.schema import BEHAVIOR_KINDS
    from yolo_robot.behaviors.sync import SyncFlash

    built: list[Behavior] = []
    for p in parts if isinstance(parts, list) else []:
        if not isinstance(p, dict):
            continue
        try:
            kind = next((k for k in BEHAVIOR_KINDS.values() if k.log_key in p), None)
            if kind is not None:
                built.append(kind.from_log(p))
            elif "sync" in p:
                built.append(SyncFlash([(float(a), float(b)) for a, b in p["sync"]]))
        except (KeyError, TypeError, ValueError, ArithmeticError, YoloError):
            continue  # a part this version cannot rebuild: its light is not shown
    return Composed(built)


@dataclass
class _Run:
    start: float
    end: float | None
    record: dict[str, Any]
    behavior: Behavior
    ctx: StartContext
    end_light: LightState


class ReplayFeed:
    """A recorded session as the panel's state at any session time: phase, behaviour and
    why, lights (re-sampled from the logged parts), touch, shape, and the events so far.

    Built in one pass over the records, so a cut-off log (no ``behavior_end``, no
    ``session_end``) is fine: what was running just runs on to the last time seen.
    """

    def __init__(self, records: Iterable[dict[str, Any]]) -> None:
        self.records: list[dict[str, Any]] = []
        for r in records:
            t = _num(r.get("t"))
            if t is not None and isinstance(r.get("type"), str):
                self.records.append({**r, "t": t})
        self.records.sort(key=lambda r: r["t"])  # stable: same-time events keep their order
        self.times: list[float] = [float(r["t"]) for r in self.records]
        self.end_time = self.times[-1] if self.times else 0.0
        self.header = next((r for r in self.records if r["type"] == EventType.SESSION_START), {})
        self.runs: list[_Run] = []
        light = OFF
        current: _Run | None = None
        for r in self.records:
            kind, t = r["type"], r["t"]
            if kind == EventType.BEHAVIOR_START:
                if current is not None:  # a start without an end: the old one stopped here
                    current.end = t
                    light = self._light(current, t)
                beh = behavior_from_parts(r.get("parts"))
                ctx = StartContext(light=light)
                end_out = beh.end_output(0.0, ctx).light if not beh.is_empty else None
                current = _Run(t, None, r, beh, ctx, end_out or light)
                self.runs.append(current)
            elif kind == EventType.BEHAVIOR_END and current is not None:
                if r.get("id") in (None, current.record.get("id")):
                    current.end = t
                    light = current.end_light
                    current = None
            elif kind == EventType.SESSION_END:
                light = OFF
        self._starts = [run.start for run in self.runs]

    @staticmethod
    def _light(run: _Run, t: float) -> LightState:
        if run.behavior.is_empty:
            return run.ctx.light
        out = run.behavior.sample(max(0.0, t - run.start), run.ctx).light
        return out if out is not None else run.ctx.light

    def _last(self, t: float, kinds: tuple[str, ...]) -> dict[str, Any] | None:
        n = bisect.bisect_right(self.times, t)
        for i in range(n - 1, -1, -1):
            record: dict[str, Any] = self.records[i]
            if record["type"] in kinds:
                return record
        return None

    def events_until(self, t: float, after: int = 0) -> list[dict[str, Any]]:
        """Records ``after``… up to session time ``t`` (by position in the log)."""
        return self.records[after : bisect.bisect_right(self.times, t)]

    def state_at(self, t: float) -> dict[str, Any]:
        """The panel's view at session time ``t`` (the keys the page reads)."""
        light = OFF
        behavior: dict[str, Any] | None = None
        i = bisect.bisect_right(self._starts, t) - 1
        ended = self._last(t, (EventType.SESSION_END,)) is not None
        if i >= 0:
            run = self.runs[i]
            running = (run.end is None and not ended) or (run.end is not None and t < run.end)
            if running:
                light = self._light(run, t)
                r = run.record
                seconds = run.behavior.total_duration
                behavior = {
                    "id": r.get("id"),
                    "name": r.get("name"),
                    "role": r.get("role"),
                    "elapsed": round(t - run.start, 3),
                    "seconds": round(seconds, 3) if math.isfinite(seconds) else None,
                    "info": {k: r[k] for k in _INFO_KEYS if k in r},
                }
            elif not ended:
                light = run.end_light
        touch = self._last(t, (EventType.TOUCH_START, EventType.TOUCH_END))
        phase = self._last(t, (EventType.PHASE,))
        shape = self._last(t, (EventType.SHAPE,))
        story_start = next((r["t"] for r in self.records if r["type"] == EventType.PHASE), None)
        story_time = 0.0 if story_start is None else max(0.0, t - story_start)
        return {
            "t": round(t, 4),
            "held": touch is not None and touch["type"] == EventType.TOUCH_START,
            "light": light.as_json(),
            "phase": str(phase.get("phase")) if phase else "none",
            "story_time": round(story_time, 3),
            "behavior": behavior,
            "shape": None
            if shape is None
            else {
                "shape": shape.get("shape"),
                Key.CONFIDENCE.value: shape.get(Key.CONFIDENCE),
                "window": shape.get("window"),
                "provisional": bool(shape.get("provisional")),
            },
            "ended": ended or t >= self.end_time,
        }
