"""The video-sync light pattern: flashes a coder can find in a video and align to the log.

A pattern of full-white flashes on dark (short, short, long by default) is unlike anything
a character does, so it is easy to spot frame by frame; it is played before the first
touch and after the goodbye, and the ``sync`` events carry each flash's on/off times, so
two marks in the video give both the offset and the drift of the video clock. It is a
behaviour like any other (the planner plays it in the ``sync`` role); the research tools
read its times back from the log.
"""

from __future__ import annotations

from collections.abc import Sequence

from yolo_robot.behaviors.base import STILL, Behavior, Output, StartContext
from yolo_robot.color import OFF, WHITE, LightState
from yolo_robot.vocab import Role

__all__ = ["DEFAULT_FLASHES", "SyncFlash"]

#: (on, off) seconds from the pattern's start: short, short, long (≥ 4 frames each at
#: 25 fps), all within 0.9 s so that it is over before a child's first touch at 1 s.
DEFAULT_FLASHES: tuple[tuple[float, float], ...] = ((0.0, 0.16), (0.32, 0.48), (0.64, 0.9))


class SyncFlash(Behavior):
    """White flashes at full brightness at the given times; dark in between and after."""

    def __init__(
        self,
        flashes: Sequence[tuple[float, float]] = DEFAULT_FLASHES,
        *,
        tail: float = 0.04,
        name: str = Role.SYNC,
    ) -> None:
        last = 0.0
        for on, off in flashes:
            if not (on >= last and off > on):
                raise ValueError("sync flashes must be (on, off) pairs in increasing order")
            last = off
        if not flashes:
            raise ValueError("a sync pattern needs at least one flash")
        self.flashes: tuple[tuple[float, float], ...] = tuple(
            (float(a), float(b)) for a, b in flashes
        )
        self.tail = float(tail)
        self.name = name
        self._light = LightState(WHITE, 255.0)

    @property
    def total_duration(self) -> float:
        return self.flashes[-1][1] + self.tail

    def sample(self, t: float, ctx: StartContext) -> Output:
        for on, off in self.flashes:
            if on <= t < off:
                return Output(self._light, STILL)
        return Output(OFF, STILL)

    def end_output(self, t: float, ctx: StartContext) -> Output:
        return Output(OFF, STILL)

    def describe(self) -> dict[str, object]:
        return {"name": self.name, "sync": [list(f) for f in self.flashes]}
