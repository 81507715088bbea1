"""Composed behaviours: simple behaviours run at the same time (spec §3)."""

from __future__ import annotations

from collections.abc import Iterable

from yolo_robot.behaviors.base import STILL, Behavior, Output, StartContext

__all__ = ["Composed"]


class Composed(Behavior):
    """Parts run together; over when all are over; an empty one is over at once.

    Where parts overlap, a running part wins over a finished one and a later part over an
    earlier one; once no light part runs, the lights keep what the last-finishing light
    part left (its end colour).

    Args:
        parts: the behaviours to run together (a composed part is flattened into its parts).
        name: its name in the log; by default its parts' names joined with ``+``.
    """

    def __init__(self, parts: Iterable[Behavior] = (), *, name: str | None = None) -> None:
        flat: list[Behavior] = []
        for p in parts:
            flat.extend(p.parts)
        self._parts = tuple(flat)
        # Parts never change, so the length is known once (it is asked every tick).
        self._total = max((p.total_duration for p in self._parts), default=0.0)
        self.name = name or ("+".join(p.name for p in self._parts) or "nothing")

    @property
    def parts(self) -> tuple[Behavior, ...]:
        return self._parts

    @property
    def is_empty(self) -> bool:
        return not self._parts

    @property
    def total_duration(self) -> float:
        return self._total

    def sample(self, t: float, ctx: StartContext) -> Output:
        if len(self._parts) == 1:  # most behaviours, every tick: the part's own output
            part = self._parts[0]
            out = part.sample(t, ctx)
            if out.motion is STILL or (not out.motion.is_still and not part.is_over(t)):
                return out
            return Output(out.light, STILL)
        light = None
        light_rank: tuple[int, float, int] = (-1, 0.0, -1)
        motion = STILL
        for i, part in enumerate(self._parts):
            out = part.sample(t, ctx)
            running = not part.is_over(t)
            if out.light is not None:
                rank = (1, 0.0, i) if running else (0, part.total_duration, i)
                if rank >= light_rank:
                    light, light_rank = out.light, rank
            if running and not out.motion.is_still:
                motion = out.motion
        return Output(light, motion)

    def end_output(self, t: float, ctx: StartContext) -> Output:
        light = None
        for part in self._parts:
            if not part.is_over(t):
                out = part.end_output(t, ctx)
                if out.light is not None:
                    light = out.light
        if light is None:
            light = self.sample(t, ctx).light
        return Output(light, STILL)

    def describe(self) -> dict[str, object]:
        return {"name": self.name, "parts": [p.describe() for p in self._parts]}
