"""The child's hand on the simulated mat: hold, move and let go of one session's robot.

One `SimulatedHand` belongs to one session, so whether the page's hand holds the robot is
known here and starts afresh with every session. Its commands only queue a call for the
session's loop (thread-safe, never waiting), so the page's event loop makes them itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from yolo_robot.body.sim import SimWorld
from yolo_robot.errors import PanelError
from yolo_robot.session import Session

__all__ = ["MAX_MOVE_COUNTS", "SimulatedHand"]

#: Largest hand movement in one message, in sensor counts (half a metre): more is absurd.
MAX_MOVE_COUNTS = 2000.0


class SimulatedHand:
    """The page's hand on one session's simulated robot (None: a real robot, no mat)."""

    def __init__(self, session: Session, world: SimWorld | None, alive: Callable[[], bool]) -> None:
        self.session = session
        self.world = world
        self._alive = alive
        #: The hand holds the robot (as asked: the world follows at the loop's next tick).
        self.held = False

    def _world(self) -> SimWorld:
        if not self._alive():
            raise PanelError("no session is running: press Start")
        if self.world is None:
            raise PanelError("this is a real robot: touch the robot itself, not the page")
        return self.world

    def hold(self) -> None:
        world = self._world()
        self.held = True
        self.session.call_soon(world.hold)

    def release(self) -> None:
        world = self._world()
        self.held = False
        self.session.call_soon(world.release)

    def move(self, dx: float, dy: float) -> None:
        """Move the held robot by a hand movement in optical-sensor counts."""
        for v in (dx, dy):
            if not (math.isfinite(v) and abs(v) <= MAX_MOVE_COUNTS):
                raise PanelError(f"a move is at most {MAX_MOVE_COUNTS:g} counts per message")
        world = self._world()
        if not self.held:
            raise PanelError("hold the robot before moving it")
        self.session.call_soon(lambda: world.nudge(dx, dy))
