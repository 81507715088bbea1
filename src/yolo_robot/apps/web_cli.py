"""The ``sim`` command: YOLO in the browser, on the simulated body.

The panel is served by `yolo_robot.web.server.serve_panel`, which ``run --panel`` and
``replay --panel`` use too; the options come from `yolo_robot.apps.options`.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import Any

from yolo_robot.apps.options import CHARACTER, PANEL, SESSION, SHAPES, STUDY, session_options


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sim",
        help="play with YOLO in a web browser (the simulator and control panel)",
        description="Serve the web simulator: a play mat with the robot, live state and "
        "controls. Loopback only unless --host is given (then an access token is required). "
        "Every session's log is kept: in --log-dir, else $YOLO_ROBOT_LOG_DIR, else logs/ "
        "in a checkout, else ~/.local/share/yolo-robot/logs.",
        parents=[PANEL, CHARACTER, SESSION, SHAPES, STUDY],
    )
    p.set_defaults(func=cmd_sim)


def cmd_sim(args: argparse.Namespace) -> int:
    from yolo_robot.characters import find_character
    from yolo_robot.session import default_log_dir
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.web import server
    from yolo_robot.web.controller import PanelController

    options = session_options(args)
    study = options.study
    if options.log_dir is None and not (study and (study.study_mode or study.participant_id)):
        # Every session the panel starts is kept (restart, new character, upload, codes);
        # a study session keeps its documented place, logs/<participant>/.
        options = replace(options, log_dir=str(default_log_dir()))
    spec = options.spec(
        find_character(options.character), recognizer=load_recognizer(args.shapes_model)
    )
    controller = PanelController(spec=spec)
    controller.start()
    kept = options.log_dir or "logs/"

    def say_where_logs_go(url: str) -> None:
        print(f"yolo-robot: each session's log is kept in {kept}", flush=True)

    return server.serve_panel(
        controller,
        host=args.host,
        port=args.port,
        open_browser=not args.no_browser,
        on_url=say_where_logs_go,
    )
