"""Commands for the real robot: ``run``, ``selftest``, ``stop-motors``, ``service``."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot.apps.options import (
    CHARACTER,
    ONE_SESSION,
    PANEL,
    SESSION,
    SHAPES,
    STUDY,
    SessionOptions,
    recognizer_for,
    session_options,
)
from yolo_robot.apps.simulate_cli import StdoutLines, event_printers
from yolo_robot.apps.stop_motors import DESCRIPTION as STOP_MOTORS_DESCRIPTION
from yolo_robot.apps.stop_motors import add_arguments as stop_motors_arguments
from yolo_robot.checks import cli_number
from yolo_robot.events import EndReason

if TYPE_CHECKING:
    from yolo_robot.body.config import RobotConfig


def load_config(path: str | None) -> RobotConfig:
    """The robot's configuration (imported only by the commands that need it: the
    reader is not cheap, and ``yolo-robot --help`` must stay fast on a Pi Zero 2)."""
    from yolo_robot.body.config import load_config as load

    return load(path)


log = logging.getLogger("yolo_robot.robot")


def register(sub: Any) -> None:
    r = sub.add_parser(
        "run",
        help="run a character on the robot (the simulator when there is no robot)",
        description="Run a character on the real robot in real time until the story ends. "
        "With no robot hardware found, say so and run the simulator instead, on the real "
        "clock too (as the robot would; --virtual-time: as fast as it computes).",
        parents=[CHARACTER, SESSION, ONE_SESSION, SHAPES, STUDY, PANEL],
    )
    r.add_argument(
        "--config",
        default=None,
        help="robot config file (default: "
        "$YOLO_ROBOT_CONFIG, else /etc/yolo-robot/robot.toml if present)",
    )
    r.add_argument(
        "--body",
        choices=("auto", "pi", "sim"),
        default="auto",
        help="auto (default): the robot if one is found, else the simulator",
    )
    r.add_argument("--scenario", default="football", help="the simulated child, without a robot")
    r.add_argument(
        "--virtual-time",
        action="store_true",
        help="on the simulator only: play the story as fast as it computes, not in real time",
    )
    r.add_argument(
        "--panel",
        action="store_true",
        help="serve the web control panel for the robot (live sensors, triggers, STOP)",
    )
    from yolo_robot.apps.hub_cli import add_run_arguments

    add_run_arguments(r)
    r.set_defaults(func=cmd_run)

    t = sub.add_parser(
        "selftest",
        help="guided check of the robot's lights, wheels, touch and optical sensor",
        description="Cycle the lights, turn each wheel both ways, read touch and the optical "
        "sensor live, print a pass/fail table. Exit 0 only if every check passes.",
    )
    t.add_argument("--config", default=None, help="robot config file")
    t.add_argument(
        "--yes",
        "-y",
        action="store_true",
        help="do not ask whether lights and wheels were seen (nobody watching)",
    )
    t.add_argument(
        "--timeout",
        type=cli_number(0, 3600, low_open=True),
        default=15.0,
        help="seconds to wait for the touch and for the push (default 15)",
    )
    t.add_argument("--stop", action="store_true", help="only stop the motors and blank the lights")
    t.set_defaults(func=cmd_selftest)

    s = sub.add_parser(
        "stop-motors",
        help="set every motor pin to 0 and blank the lights (safe after a crash)",
        description=STOP_MOTORS_DESCRIPTION,
    )
    stop_motors_arguments(s)
    s.set_defaults(func=cmd_stop_motors)

    v = sub.add_parser("service", help="start a character at power-up (systemd)")
    vsub = v.add_subparsers(dest="action", metavar="ACTION", required=True)
    i = vsub.add_parser("install", help="write, enable and start the systemd unit")
    i.add_argument("--character", "-c", default=None, help="a shipped name or a .toml file")
    i.add_argument("--config", default=None, help="robot config file for the service")
    i.add_argument(
        "--user",
        default=service_user(),
        help="the service's own system user (default %(default)s, made by systemd-sysusers)",
    )
    i.add_argument(
        "--privileged",
        action="store_true",
        help="run as root with /dev/mem: only for a jewel on GPIO 12 etc. of a Pi 1-4 "
        '(lights.driver = "pin", rpi_ws281x); docs/robot.md',
    )
    i.add_argument("--no-start", action="store_true", help="enable only; start at next boot")
    i.add_argument("--print", action="store_true", help="print the unit instead of installing")
    i.add_argument("--root", default="/", help=argparse.SUPPRESS)
    u = vsub.add_parser("uninstall", help="stop, disable and remove the unit")
    u.add_argument("--root", default="/", help=argparse.SUPPRESS)
    st = vsub.add_parser("status", help="is it installed, and what systemd says")
    st.add_argument("--root", default="/", help=argparse.SUPPRESS)
    v.set_defaults(func=cmd_service)


def service_user() -> str:
    from yolo_robot.apps.service import SERVICE_USER

    return SERVICE_USER


def _logging() -> None:
    logging.basicConfig(level=logging.INFO, format="yolo-robot: %(levelname)s: %(message)s")


def cmd_run(args: argparse.Namespace, **inject: Any) -> int:
    """``inject`` (tests): ``detection``, ``body``, ``make_body``, ``clock``, ``max_seconds``."""
    from yolo_robot.body.pi import detect

    _logging()
    options = session_options(args)
    joined = _hub_login(args)
    if args.body == "sim":
        return _sim_or_panel(args, options, joined)
    detection = inject.get("detection") or detect(
        lights_driver=load_config(args.config).lights.driver
    )
    if args.body == "auto" and not detection.ok:
        print(f"yolo-robot: {detection.summary()}; running the simulator instead", flush=True)
        return _sim_or_panel(args, options, joined)
    if joined is not None:
        from yolo_robot.apps.hub_cli import run_joined

        return run_joined(args, options, joined, load_config(args.config), **inject)
    if args.panel:
        return _panel(args, options, load_config(args.config), **inject)
    return _run_robot(args, options, **inject)


def _hub_login(args: argparse.Namespace) -> Any:
    """The hub login to join with (--hub / --hub-credentials, else the config's [hub])."""
    config = load_config(args.config)
    asked = getattr(args, "hub", None) or getattr(args, "hub_credentials", None)
    if not asked and config.hub.url is None and config.hub.credentials is None:
        return None
    from yolo_robot.apps.hub_cli import hub_login_for

    return hub_login_for(args, config)


def _sim_or_panel(args: argparse.Namespace, options: SessionOptions, joined: Any) -> int:
    if joined is not None:
        from yolo_robot.apps.hub_cli import run_joined

        return run_joined(args, options, joined, None)
    return _panel(args, options, None) if args.panel else _simulate(args, options)


def _panel(
    args: argparse.Namespace,
    options: SessionOptions,
    config: RobotConfig | None,
    **inject: Any,
) -> int:
    """The web panel, steering the robot (``config``) or, without one, the simulator."""
    from yolo_robot.body.base import Body
    from yolo_robot.body.pi import PiBody, build_pi_body
    from yolo_robot.characters import find_character
    from yolo_robot.provenance import robot_config_setup
    from yolo_robot.web import server
    from yolo_robot.web.controller import PanelController

    body_model = (PiBody if config is not None else Body).shapes_model
    spec = options.spec(
        find_character(options.character),
        recognizer=recognizer_for(body_model, args, config),
        metadata=robot_config_setup(config) if config is not None else {},
    )
    make_body = None
    if config is not None:
        robot_config = config
        make_body = inject.get("make_body") or (lambda: build_pi_body(robot_config))
    controller = PanelController(spec=spec, make_body=make_body)
    controller.start()
    return server.serve_panel(
        controller,
        host=args.host,
        port=args.port,
        open_browser=not args.no_browser,
        title="YOLO robot" if config is not None else "YOLO",
    )


def _simulate(args: argparse.Namespace, options: SessionOptions) -> int:
    from yolo_robot.apps.simulate_cli import simulate_session

    # The study options travel too: a study run on the simulator must log like one on the
    # robot (header, sync flashes, logs/<participant>/), not silently lose them.
    # On the real clock, as the robot would play it: a maker who types ``run`` without a
    # robot sees the robot's behaviour in real time (``--virtual-time``: a quick check).
    return simulate_session(
        options, scenario=args.scenario, realtime=not getattr(args, "virtual_time", False)
    )


def _run_robot(args: argparse.Namespace, options: SessionOptions, **inject: Any) -> int:
    """``inject`` (tests): ``body``, ``clock``, ``max_seconds``, ``notifier``."""
    from yolo_robot.apps.sdnotify import SdNotifier
    from yolo_robot.body.pi import build_pi_body
    from yolo_robot.characters import find_character
    from yolo_robot.clock import RealClock
    from yolo_robot.launch import build_session
    from yolo_robot.provenance import robot_config_setup
    from yolo_robot.session import ASKED_TO_STOP

    # Everything that can be wrong in files is checked before any pin is claimed.
    config = load_config(args.config)
    character = find_character(options.character)
    body = inject.get("body") or build_pi_body(config)
    recognizer = recognizer_for(body.shapes_model, args, config)
    out = StdoutLines()  # a closed pipe silences the printing, never the robot
    notifier = inject.get("notifier") or SdNotifier()
    spec = options.spec(
        character,
        body=body,
        clock=inject.get("clock") or RealClock(),
        recognizer=recognizer,
        metadata=robot_config_setup(config),
        max_seconds=inject.get("max_seconds"),
        handle_signals=True,
        log_listeners=event_printers(options, out),
        # Under systemd: READY=1 at the first tick (the body is open), then WATCHDOG=1
        # from the loop's own ticks, so a hung loop is killed and ExecStopPost stops it.
        tick_listeners=(notifier.on_tick,) if notifier.enabled else (),
    )
    session = build_session(spec)
    print(f"yolo-robot: {character.name} on the robot, seed {session.seed}", flush=True)
    try:
        result = session.run()
    finally:
        notifier.stopping()
        notifier.close()
    print(f"session ended: {result.reason} after {result.seconds:.1f} s, {result.ticks} ticks")
    if session.log.path is not None:
        print(f"log written to {session.log.path}")
    # A stop asked for (systemctl stop, Ctrl-C) is not a failure: systemd must not restart.
    return 0 if result.reason == EndReason.STORY_END or result.reason in ASKED_TO_STOP else 1


def cmd_selftest(args: argparse.Namespace, **inject: Any) -> int:
    """``inject`` (tests): ``body``, ``console``, ``clock``, ``sleep``."""
    import time

    from yolo_robot.apps.selftest import (
        SelftestOptions,
        TerminalConsole,
        format_table,
        run_selftest,
    )
    from yolo_robot.body.pi import build_pi_body, detect

    if args.stop:
        return cmd_stop_motors(args, **inject)
    _logging()
    body = inject.get("body")
    if body is None:
        config = load_config(args.config)
        detection = detect(lights_driver=config.lights.driver)
        if not detection.ok:
            print(f"yolo-robot: {detection.summary()}; nothing to test", file=sys.stderr)
            return 2
        # Lights that cannot start are a failed check, and the wheels, touch and sensor are
        # still checked (lights.required = true: nothing runs without them).
        body = build_pi_body(config)
    options = SelftestOptions(
        assume_yes=args.yes, touch_timeout=args.timeout, push_timeout=args.timeout
    )
    console = inject.get("console") or TerminalConsole()
    results = run_selftest(
        body,
        console,
        options,
        clock=inject.get("clock") or time.monotonic,
        sleep=inject.get("sleep") or time.sleep,
    )
    end_live = getattr(console, "end_live", None)
    if end_live is not None:
        end_live()
    print(format_table(results))
    return 0 if results and all(r.passed for r in results) else 1


def cmd_stop_motors(args: argparse.Namespace, **inject: Any) -> int:
    """Claim the motor pins, drive them to 0, blank the lights; each part on its own."""
    from yolo_robot.apps.stop_motors import runtime_of, stop_motors

    _logging()
    return stop_motors(
        args.config,
        runtime=runtime_of(args),
        pin_factory=inject.get("pin_factory"),
        pixels_factory=inject.get("pixels_factory"),
    )


def cmd_service(args: argparse.Namespace) -> int:
    from yolo_robot.apps import service

    root = Path(args.root)
    if args.action == "install":
        config = str(Path(args.config).resolve()) if args.config else None
        character = args.character
        if character and Path(character).suffix == ".toml":
            character = str(Path(character).resolve())
        if character:
            from yolo_robot.characters import find_character

            find_character(character)  # a bad character fails now, not at every boot
        if config:
            load_config(config)
        spec = service.ServiceSpec(
            character=character, config=config, user=args.user, privileged=args.privileged
        )
        if args.print:
            print(service.unit_text(spec), end="")
            return 0
        path = service.install(spec, root=root, start=not args.no_start)
        print(f"installed {path}")
        if root == Path("/"):
            print(
                "the robot now runs its character at power-up; "
                "`yolo-robot service status` shows how it is doing"
            )
        return 0
    if args.action == "uninstall":
        removed = service.uninstall(root=root)
        print("removed" if removed else f"{service.UNIT_NAME} was not installed")
        return 0
    return service.status(root=root)
