"""The child's hand on the simulated mat: hold, move and let go of one session's robot.

One `SimulatedHand` belongs to one session, so whether the page's hand holds the robot, and
which page's, is known here only and starts afresh with every session (a page that goes
away lets go of its own hold: ``let_go``). Its commands only queue a call for the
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
        #: Who holds it (a page's connection; None: unnamed).
        self.holder: object = None

    def _world(self) -> SimWorld:
        if not self._alive():
            raise PanelError("no session is running: press Start")
        if self.world is None:
            raise PanelError("this is a real robot: touch the robot itself, not the page")
        return self.world

    def hold(self, holder: object = None) -> None:
        world = self._world()
        self.held, self.holder = True, holder
        self.session.call_soon(world.hold)

    def release(self) -> None:
        world = self._world()
        self.held, self.holder = False, None
        self.session.call_soon(world.release)

    def let_go(self, holder: object) -> None:
        """Release the robot if ``holder`` holds it (its page went away), else nothing."""
        if self.held and holder is not None and self.holder is holder:
            self.release()

    def move(self, dx: float, dy: float) -> None:
        """Move the held robot by a hand movement in optical-sensor counts."""
        for v in (dx, dy):
            if not (math.isfinite(v) and abs(v) <= MAX_MOVE_COUNTS):
                raise PanelError(f"a move is at most {MAX_MOVE_COUNTS:g} counts per message")
        world = self._world()
        if not self.held:
            raise PanelError("hold the robot before moving it")
        self.session.call_soon(lambda: world.nudge(dx, dy))
