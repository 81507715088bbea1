"""The ``sim`` command: YOLO in the browser, on the simulated body.

The panel is served by :func:`yolo_robot.web.server.serve_panel`, which ``run --panel`` and
``replay --panel`` use too; the options come from :mod:`yolo_robot.apps.options`.
"""

from __future__ import annotations

import argparse
from typing import Any

from yolo_robot.apps.options import CHARACTER, PANEL, SESSION, SHAPES, STUDY, session_options


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sim",
        help="play with YOLO in a web browser (the simulator and control panel)",
        description="Serve the web simulator: a play mat with the robot, live state and "
        "controls. Loopback only unless --host is given (then an access token is required).",
        parents=[PANEL, CHARACTER, SESSION, SHAPES, STUDY],
    )
    p.set_defaults(func=cmd_sim)


def cmd_sim(args: argparse.Namespace) -> int:
    from yolo_robot.characters import find_character
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.web import server
    from yolo_robot.web.controller import PanelController

    options = session_options(args)
    spec = options.spec(
        find_character(options.character), recognizer=load_recognizer(args.shapes_model)
    )
    controller = PanelController(spec=spec)
    controller.start()
    return server.serve_panel(
        controller, host=args.host, port=args.port, open_browser=not args.no_browser
    )
