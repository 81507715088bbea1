"""The web simulator and control panel: an ASGI app over a thread-safe session controller."""

from yolo_robot.web.app import create_app
from yolo_robot.web.controller import PanelController, PanelError

__all__ = ["PanelController", "PanelError", "create_app"]
