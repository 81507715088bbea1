"""The web simulator and control panel: an ASGI app over a thread-safe session controller.

``create_app`` is imported on first use (PEP 562), so a robot that only runs sessions
through `PanelController` (a robot joined to a classroom hub) does not load the
ASGI framework: about 0.1 s of start-up per robot process, which a classroom of 30
simulated robots on one laptop pays 30 times.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from yolo_robot.web.controller import PanelController, PanelError

if TYPE_CHECKING:
    from yolo_robot.web.app import create_app

__all__ = ["PanelController", "PanelError", "create_app"]


def __getattr__(name: str) -> Any:
    if name == "create_app":
        from yolo_robot.web.app import create_app

        return create_app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
