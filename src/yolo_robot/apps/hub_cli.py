"""The classroom: ``hub`` (panel + collector + broker), ``hub add-robot``, ``fleet simulate``.

Also `run_joined`, what ``yolo-robot run --hub URL --hub-credentials FILE`` does:
the robot plays its character as ``run`` would, and an MQTT client beside the session
reports to the hub and takes its commands. paho is imported only here, inside functions.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot.checks import cli_integer

if TYPE_CHECKING:
    from collections.abc import Callable

    from yolo_robot.apps.options import SessionOptions
    from yolo_robot.body.config import RobotConfig
    from yolo_robot.hub.broker import Broker, HubLogin
    from yolo_robot.web.controller import PanelController

DEFAULT_HUB_PORT = 8766
#: Most simulated robots one ``fleet simulate`` starts (each is a process of its own).
MAX_FLEET = 200
DEFAULT_DATA = "yolo-hub"


def register(sub: Any) -> None:
    h = sub.add_parser(
        "hub",
        help="the classroom panel: many robots on one page, their logs collected",
        description="Serve the classroom panel at http://localhost:8766/ and collect every "
        "robot's log. Without --broker it starts its own Mosquitto with a generated config "
        "in DIR/broker/ and stops it on exit.",
    )
    _data_argument(h)
    h.add_argument("--host", default="127.0.0.1", help="address of the page (default 127.0.0.1)")
    h.add_argument(
        "--port",
        type=_port,
        default=DEFAULT_HUB_PORT,
        help=f"port of the page (default {DEFAULT_HUB_PORT})",
    )
    h.add_argument("--broker", default=None, help="use this broker (mqtt://HOST:PORT)")
    h.add_argument(
        "--mqtt-port", type=_port, default=1883, help="port of the hub's own broker (default 1883)"
    )
    h.add_argument(
        "--mqtt-bind",
        default="127.0.0.1",
        help="address the hub's broker listens on (default loopback: give the laptop's "
        "address or 0.0.0.0 for real robots)",
    )
    h.add_argument("--tls-port", type=_port, default=None, help="also a TLS listener on this port")
    h.add_argument("--tls-cert", default=None, help="PEM certificate of the TLS listener")
    h.add_argument("--tls-key", default=None, help="PEM key of the TLS listener")
    h.add_argument("--no-browser", action="store_true", help="do not open a web browser")
    h.set_defaults(func=cmd_hub)
    hs = h.add_subparsers(
        dest="hub_action",
        metavar="[ACTION]",
        title="actions (without one, the hub serves the panel)",
    )
    a = hs.add_parser(
        "add-robot",
        help="a robot's login: password + ACL for the broker, a file to copy onto the robot",
    )
    a.add_argument("name", help="the robot's name (lower-case letters, digits, - and _)")
    _data_argument(a, inherit=True)
    a.add_argument("--url", default=None, help="the broker URL the robot uses (default: the hub's)")
    a.add_argument("--reset", action="store_true", help="issue a new password for this robot")
    a.set_defaults(func=cmd_add_robot)

    f = sub.add_parser("fleet", help="many simulated robots joined to a hub (demos, load tests)")
    fs = f.add_subparsers(dest="fleet_action", metavar="ACTION", required=True)
    s = fs.add_parser(
        "simulate",
        help="N simulated robots, each its own process with its own login",
        description="Start N simulated robots (sim01, sim02, ...) that join the hub; print "
        "their process ids; stop them all on Ctrl-C.",
    )
    s.add_argument(
        "--robots",
        type=cli_integer(1, MAX_FLEET, what="a number of robots"),
        required=True,
        help=f"how many robots (1-{MAX_FLEET})",
    )
    _data_argument(s)
    s.add_argument("--broker", default=None, help="broker URL (default: the hub's in DIR)")
    s.add_argument("--scenario", default="football", help="the simulated child's scenario")
    s.add_argument("--character", "-c", default="exuberant", help="character of every robot")
    s.add_argument("--prefix", default="sim", help="robot names: PREFIX01, PREFIX02, ...")
    s.add_argument(
        "--detach", action="store_true", help="leave the robots running and exit at once"
    )
    s.set_defaults(func=cmd_fleet_simulate)


def _data_argument(p: argparse.ArgumentParser, *, inherit: bool = False) -> None:
    """``inherit``: a sub-command's ``--data`` that, when not given, keeps the one given
    before the sub-command (``hub --data X add-robot r01``) instead of the default."""
    p.add_argument(
        "--data",
        default=argparse.SUPPRESS if inherit else DEFAULT_DATA,
        help=f"the hub's folder: broker config, logins, collected logs (default ./{DEFAULT_DATA})",
    )


def _port(text: str) -> int:
    """A TCP port, refused by argparse (with the option's name) outside 1-65535."""
    try:
        port = int(text)
    except ValueError:
        port = 0
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number 1-65535")
    return port


def _group(text: str) -> str:
    """A group name as topics take it: ``bad/+#`` would subscribe to other groups' topics."""
    from yolo_robot.hub.topics import HubError, check_name

    try:
        return check_name(text, "group name")
    except HubError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_run_arguments(p: argparse.ArgumentParser) -> None:
    """``run``'s options to join a hub (robot_cli adds them to its parser)."""
    p.add_argument("--hub", default=None, help="join the hub's broker at mqtt://HOST:PORT")
    p.add_argument(
        "--hub-credentials", default=None, help="the robot's login file (from hub add-robot)"
    )
    p.add_argument(
        "--hub-group",
        action="append",
        default=[],
        type=_group,
        help="also take commands to this group",
    )


# -- hub ------------------------------------------------------------------------------------
def _hub_url(data: Path) -> str:
    from yolo_robot.hub.broker import DEFAULT_MQTT_PORT, load_login

    path = data / "hub-login.toml"
    return load_login(path).url if path.exists() else f"mqtt://127.0.0.1:{DEFAULT_MQTT_PORT}"


def cmd_add_robot(args: argparse.Namespace) -> int:
    from yolo_robot.hub.broker import ROBOT_LOGIN_PATH, add_robot, parse_url, robots_url
    from yolo_robot.net import is_loopback

    data = Path(args.data)
    url = args.url or robots_url(data)
    path = add_robot(data, args.name, url, reset=args.reset)
    print(f"login of robot {args.name} written to {path}")
    if args.url is None and is_loopback(parse_url(url).host):
        print(
            f"yolo-robot: the login points at {url}, which only a robot simulated on this "
            "laptop reaches"
            + ("" if (data / "hub-login.toml").exists() else f" (no hub has started on {data})")
            + ": for a real robot start the hub with --mqtt-bind 0.0.0.0 first, or give "
            "--url mqtt://ADDRESS:PORT (the address robots reach this laptop at)",
            file=sys.stderr,
        )
    print(
        f"copy it onto the robot as {ROBOT_LOGIN_PATH} (keep it private) and join with:\n"
        f"  yolo-robot run --hub-credentials {ROBOT_LOGIN_PATH}\n"
        "or in the robot config (docs/robot.md):\n"
        f'  [hub]\n  credentials = "{ROBOT_LOGIN_PATH}"'
    )
    return 0


def join_hint(data: Path, for_robots: str) -> str:
    """The hub's line on how a robot joins: the real login path and the robots' URL."""
    from yolo_robot.hub.broker import ROBOT_LOGIN_PATH

    login = data / "robots" / "NAME.toml"
    if not for_robots:
        return (
            f"yolo-robot: the broker listens on every interface but this machine's network "
            f"address was not found: add a robot with `yolo-robot hub add-robot NAME --data "
            f"{data} --url mqtt://ADDRESS:PORT` (the address robots reach this laptop at)"
        )
    return (
        f"yolo-robot: add a robot with `yolo-robot hub add-robot NAME --data {data}` (it "
        f"writes {login}: copy it onto the robot as {ROBOT_LOGIN_PATH}); the robot joins "
        f"{for_robots} with `yolo-robot run --hub-credentials {ROBOT_LOGIN_PATH}`"
    )


def cmd_hub(args: argparse.Namespace) -> int:
    from yolo_robot.hub.broker import Broker, BrokerSettings, HubFolderLock, parse_url
    from yolo_robot.hub.mqtt import paho
    from yolo_robot.web.server import bind

    paho()  # a missing paho is said before anything starts
    _log_to_terminal()
    data = Path(args.data)
    broker: Broker | None = None
    if args.broker:
        parse_url(args.broker)
        url = for_robots = args.broker
    else:
        broker = Broker(
            data,
            BrokerSettings(
                port=args.mqtt_port,
                bind=args.mqtt_bind,
                tls_port=args.tls_port,
                tls_cert=args.tls_cert,
                tls_key=args.tls_key,
            ),
        )
        url = broker.url
        for_robots = broker.robots_url()
    # Everything that can be refused is refused before the folder changes: the page's
    # port, another hub on this folder, the broker's start (hub-login.toml, which
    # add-robot and the fleet read, is put back if the hub does not come up).
    lock = HubFolderLock(data)
    lock.acquire()
    try:
        sock = bind(args.host, args.port)
        try:
            lost_broker = _serve_hub(args, data, sock, broker, url, for_robots)
        finally:
            sock.close()
    finally:
        lock.release()
    if lost_broker:  # a failure, for systemd's Restart=on-failure and for scripts
        print("yolo-robot: hub stopped: its Mosquitto could not be started again", flush=True)
        return 1
    print("yolo-robot: hub stopped", flush=True)
    return 0


def _serve_hub(
    args: argparse.Namespace,
    data: Path,
    sock: Any,
    broker: Broker | None,
    url: str,
    for_robots: str,
) -> bool:
    """Serve until stopped; True if it stopped because its Mosquitto could not restart."""
    import uvicorn

    from yolo_robot.hub.app import create_hub_app
    from yolo_robot.hub.broker import hub_login
    from yolo_robot.hub.collector import Collector
    from yolo_robot.web.server import _has_browser, panel_security, panel_url

    login_file = data / "hub-login.toml"
    before = login_file.read_bytes() if login_file.exists() else None
    collector: Collector | None = None
    up = False
    stopping = threading.Event()
    lost_broker = threading.Event()
    try:
        login = hub_login(data, url, for_robots)
        if broker is not None:
            broker.start()
            print(f"yolo-robot: Mosquitto (pid {broker.pid}) on {url}, config {broker.conf}")
        collector = Collector(data, login)
        collector.start()
        token, allowed = panel_security(args.host)
        app = create_hub_app(collector, token=token, allowed_hosts=allowed)
        page = panel_url(args.host, sock.getsockname()[1], token)
        print(f"yolo-robot: the classroom panel is at {page}", flush=True)
        print(join_hint(data, for_robots), flush=True)
        config = uvicorn.Config(app, log_level="warning", lifespan="on")
        server = uvicorn.Server(config)
        if not args.no_browser and _has_browser():
            import webbrowser

            threading.Timer(0.5, lambda: webbrowser.open(page)).start()
        if broker is not None:
            threading.Thread(
                target=_watch_broker,
                args=(broker, stopping, lambda: _stop_server(server, lost_broker)),
                name="yolo-hub-broker-watch",
                daemon=True,
            ).start()
        signal.signal(signal.SIGTERM, lambda s, f: setattr(server, "should_exit", True))
        up = True
        with contextlib.suppress(KeyboardInterrupt):
            server.run(sockets=[sock])
    finally:
        stopping.set()
        if collector is not None:
            collector.close()
        if broker is not None:
            broker.stop()
        if not up:
            if before is None:
                login_file.unlink(missing_ok=True)
            else:
                login_file.write_bytes(before)
    return lost_broker.is_set()


def _log_to_terminal() -> None:
    """The hub's and the collector's warnings (a lost broker, a refused login), in the same
    form as ``run``'s."""
    import logging

    logging.basicConfig(level=logging.WARNING, format="yolo-robot: %(levelname)s: %(message)s")


def _stop_server(server: Any, lost_broker: threading.Event) -> None:
    lost_broker.set()
    server.should_exit = True


def _watch_broker(broker: Broker, stopping: threading.Event, stop_hub: Callable[[], None]) -> None:
    """Start the hub's own Mosquitto again if it ends under the hub (its store keeps the
    queued lines); if it cannot start, say so and stop the hub rather than serve a page
    whose every command fails."""
    from yolo_robot.hub.topics import HubError

    while not stopping.wait(0.5):
        process = broker.process
        if process is None or process.poll() is None:
            continue
        print(
            f"yolo-robot: the hub's Mosquitto (pid {process.pid}) ended with code "
            f"{process.returncode}; starting it again",
            file=sys.stderr,
            flush=True,
        )
        try:
            broker.start()
        except HubError as exc:
            print(f"yolo-robot: {exc}; the hub stops", file=sys.stderr, flush=True)
            stop_hub()
            return
        print(f"yolo-robot: Mosquitto (pid {broker.pid}) on {broker.url} again", flush=True)


# -- fleet ----------------------------------------------------------------------------------
def robot_command(
    login_file: Path, log_dir: Path, *, scenario: str = "football", character: str = "exuberant"
) -> list[str]:
    """The command line of one simulated robot process joined to a hub."""
    return [
        sys.executable,
        "-m",
        "yolo_robot.apps.cli",
        "run",
        "--body",
        "sim",
        "--hub-credentials",
        str(login_file),
        "--scenario",
        scenario,
        "--character",
        character,
        "--log-dir",
        str(log_dir),
        "--quiet",
    ]


#: Simulated robots stand in for robots with processors of their own. On the hub's laptop
#: they run below the broker and the hub (``nice`` 10), so that 30 of them, busy ending
#: their sessions at a STOP ALL, do not hold up the messages the hub is waiting for.
FLEET_NICE = 10
#: And within a simulated robot joined to a hub, the play (the session thread) runs at the
#: lowest priority, below paho's thread that answers the hub: on a shared laptop, 30
#: robots' simulated play must not hold up a STOP ALL's answers. The sender stays at the
#: process's priority: its state is the robot's heartbeat (a late one reads ``lost``). A
#: real robot has its own processor and keeps its session thread, which drives the
#: motors, at normal priority.
SIM_PLAY_NICE = 19


def fleet_process(cmd: list[str], env: dict[str, str] | None = None) -> subprocess.Popen[bytes]:
    """Start one simulated robot (``cmd`` from `robot_command`) as the fleet does.

    Also one BLAS thread: the recogniser's matrices are tiny, and every extra thread costs
    start-up and idle CPU in each of 30 processes (a robot starts in 0.30 s of CPU
    instead of 0.42 s).
    """
    nice = shutil.which("nice")
    full = [nice, "-n", str(FLEET_NICE), *cmd] if nice else cmd
    env = {**(os.environ if env is None else env), "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.Popen(full, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, env=env)


def spawn_fleet(
    data: Path,
    count: int,
    *,
    url: str,
    prefix: str = "sim",
    scenario: str = "football",
    character: str = "exuberant",
) -> list[tuple[str, subprocess.Popen[bytes]]]:
    """Logins (made if missing) and one process per simulated robot.

    Every login is made before the first robot starts, and a robot that cannot be started
    stops the ones already started: a failure never leaves half a fleet playing. A login
    that exists is kept as it is (a robot may hold a copy): a fleet robot whose login
    points elsewhere is told ``url`` on its command line. A robot of this fleet already
    playing on the machine (a second ``fleet simulate`` on the folder) stops it all
    before anything starts.
    """
    from yolo_robot.hub.broker import LoginLock, add_robot, load_login
    from yolo_robot.hub.topics import HubError, check_name

    if not 1 <= count <= 500:
        raise HubError(f"--robots {count}: give 1 to 500 robots")
    check_name(f"{prefix}01")
    names = [f"{prefix}{i:02d}" for i in range(1, count + 1)]
    playing = [
        n
        for n in names
        if (data / "robots" / f"{n}.toml").is_file()
        and LoginLock(data / "robots" / f"{n}.toml", n).taken()
    ]
    if playing:
        raise HubError(
            f"{', '.join(playing)} already play from {data} on this machine (another "
            "`fleet simulate` on this folder?): stop them first, or give --prefix"
        )
    commands = []
    for name in names:
        login_file = data / "robots" / f"{name}.toml"
        if not login_file.exists():
            add_robot(data, name, url)
        cmd = robot_command(
            login_file, data / "fleet" / name, scenario=scenario, character=character
        )
        if load_login(login_file).url != url:
            cmd += ["--hub", url]
        commands.append((name, cmd))
    out: list[tuple[str, subprocess.Popen[bytes]]] = []
    try:
        for name, cmd in commands:
            out.append((name, fleet_process(cmd)))
    except BaseException:
        stop_fleet(out)
        raise
    return out


def stop_fleet(fleet: list[tuple[str, subprocess.Popen[bytes]]], timeout: float = 10.0) -> None:
    for _, p in fleet:
        if p.poll() is None:
            p.send_signal(signal.SIGCONT)
            p.terminate()
    for _, p in fleet:
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


#: How long ``fleet simulate --detach`` watches its robots before it leaves them: a robot
#: that cannot start (a broken install, a full disk) dies within this, and the user hears
#: of it instead of reading "started" over a fleet that is not there.
FLEET_SETTLE_S = 3.0


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


class _FleetWatch:
    """Says once which robots of a fleet have exited, with their exit codes."""

    def __init__(self, fleet: list[tuple[str, subprocess.Popen[bytes]]]) -> None:
        self.fleet = fleet
        self.told: set[str] = set()

    def check(self) -> bool:
        """Report the robots that exited since the last check; True while one still runs."""
        for name, p in self.fleet:
            rc = p.poll()
            if rc is not None and name not in self.told:
                self.told.add(name)
                how = f"was killed by {_signal_name(-rc)}" if rc < 0 else f"exited with code {rc}"
                print(f"yolo-robot: {name} (pid {p.pid}) {how}", file=sys.stderr)
        return len(self.told) < len(self.fleet)

    def all_gone(self) -> str:
        return (
            f"yolo-robot: all {len(self.fleet)} simulated robots exited: none plays "
            "(their messages are above)"
        )


def cmd_fleet_simulate(args: argparse.Namespace) -> int:
    from yolo_robot.characters.loader import find_character
    from yolo_robot.hub.broker import parse_url
    from yolo_robot.scenario import find_scenario

    data = Path(args.data)
    url = args.broker or _hub_url(data)
    parse_url(url)
    # Checked here once, so that a misspelt name is one message, not 30 robots dying.
    find_character(args.character)
    find_scenario(args.scenario)
    fleet = spawn_fleet(
        data,
        args.robots,
        url=url,
        prefix=args.prefix,
        scenario=args.scenario,
        character=args.character,
    )
    for name, p in fleet:
        print(f"{name} pid {p.pid}", flush=True)
    watch = _FleetWatch(fleet)
    if args.detach:
        deadline = time.monotonic() + FLEET_SETTLE_S
        try:
            while watch.check() and time.monotonic() < deadline:
                time.sleep(0.1)
        except KeyboardInterrupt:  # before it said the fleet was left running: none is
            stop_fleet(fleet)
            raise
        if not watch.check():
            print(watch.all_gone(), file=sys.stderr)
            return 1
        return 0
    print(f"yolo-robot: {len(fleet)} simulated robots on {url}; Ctrl-C stops them", flush=True)
    done = threading.Event()
    previous = signal.signal(signal.SIGTERM, lambda s, f: done.set())
    try:
        while not done.wait(0.5):
            if not watch.check():
                print(watch.all_gone(), file=sys.stderr)
                return 1
    except KeyboardInterrupt:
        pass
    finally:
        stop_fleet(fleet)
        signal.signal(signal.SIGTERM, previous)
    return 0


# -- a robot joining ------------------------------------------------------------------------
def hub_login_for(args: argparse.Namespace, config: RobotConfig | None) -> HubLogin | None:
    """The login ``run`` joins with: the command line first, then the robot config."""
    from yolo_robot.hub.broker import HUB_USER, load_login, parse_url
    from yolo_robot.hub.topics import HubError

    url = getattr(args, "hub", None)
    creds = getattr(args, "hub_credentials", None)
    hub_config = config.hub if config is not None else None
    if hub_config is not None:
        url = url or hub_config.url
        creds = creds or hub_config.credentials
    if url is None and creds is None:
        return None
    if creds is None:
        raise HubError(
            "joining a hub needs the robot's login: --hub-credentials FILE "
            "(made by `yolo-robot hub add-robot NAME` on the hub)"
        )
    login = load_login(creds)
    if login.robot == HUB_USER:
        raise HubError(
            f"{creds}: this is the hub's own login, not a robot's: give the robot the file "
            "`yolo-robot hub add-robot NAME` writes (DIR/robots/NAME.toml)"
        )
    if url is not None:
        parse_url(url)
        login = replace(login, url=url)
    return login


def joined_controller(
    args: argparse.Namespace,
    options: SessionOptions,
    login: HubLogin,
    config: RobotConfig | None,
    **inject: Any,
) -> tuple[PanelController, Path]:
    """The sessions of a robot joined to the hub and the folder of their logs.

    A simulated robot's child comes from ``--scenario``, drawn with each session's seed
    (chosen by the session builder and logged), so every session re-runs from its log.
    ``inject`` (tests): ``make_body``, ``clock_factory``.
    """
    from yolo_robot.apps.options import recognizer_for
    from yolo_robot.body.base import Body
    from yolo_robot.characters import find_character
    from yolo_robot.scenario import Scenario, find_scenario
    from yolo_robot.web.controller import PanelController

    character = find_character(options.character)
    make_body: Any = None  # the simulator, its child played from the scenario
    scenario: Scenario | None = None
    body_model = Body.shapes_model
    if config is None:
        scenario = find_scenario(args.scenario)
    else:
        from yolo_robot.body.pi import PiBody, build_pi_body

        robot_config = config
        make_body = inject.get("make_body") or (lambda: build_pi_body(robot_config))
        body_model = PiBody.shapes_model
    log_dir = Path(options.log_dir or (Path(options.log).parent if options.log else "logs"))
    spec = replace(
        options.spec(character, recognizer=recognizer_for(body_model, args, config)),
        log=None,  # one file per session, in the folder (the robot's journal)
        log_dir=log_dir,
        scenario=scenario,
        metadata={"hub_robot": login.robot},
    )
    play_nice = SIM_PLAY_NICE if config is None else None
    controller = PanelController(
        spec=spec,
        make_body=make_body,
        adjustable_time=False,
        session_nice=play_nice,
        simulated=False,  # a robot of the hub: its page shows no mat to drag
        clock_factory=inject.get("clock_factory"),
    )
    return controller, log_dir


def run_joined(
    args: argparse.Namespace,
    options: SessionOptions,
    login: HubLogin,
    config: RobotConfig | None,
    **inject: Any,
) -> int:
    """Play on the robot (``config``; None: the simulator), joined to the hub until stopped.

    Each session's log is written locally (``--log-dir``, default ./logs) as by ``run``:
    that file is the journal the hub's copy is checked against.
    """
    from yolo_robot.hub.broker import LoginLock
    from yolo_robot.hub.robot import RobotAgent

    controller, log_dir = joined_controller(args, options, login, config, **inject)
    agent = RobotAgent(
        controller,
        login,
        groups=tuple(getattr(args, "hub_group", []) or []),
        info={"simulated": config is None},
        journal_dir=log_dir if log_dir.is_dir() else None,
    )
    lock = LoginLock(login.source, login.robot)
    if Path(login.source).is_file():
        lock.acquire()  # before anything plays: a second copy of this robot is refused
    done = threading.Event()
    previous = {
        s: signal.signal(s, lambda n, f: done.set()) for s in (signal.SIGTERM, signal.SIGINT)
    }
    agent.start()
    print(f"yolo-robot: {login.robot} joins the hub at {login.url}", flush=True)
    try:
        controller.start()
        if getattr(args, "panel", False):
            from yolo_robot.web.server import serve_panel

            # The robot's own live view; the hub's tile links to it (until Ctrl-C).
            serve_panel(
                controller,
                host=args.host,
                port=args.port,
                open_browser=not args.no_browser,
                title="YOLO robot" if config is not None else "YOLO",
                on_url=lambda url: agent.set_info(panel_url=url),
            )
        else:
            while not done.wait(0.5):
                pass
    finally:
        controller.shutdown()  # the robot is safe first, then the hub is told
        agent.close()
        lock.release()
        for s, h in previous.items():
            signal.signal(s, h)
    print(f"yolo-robot: {login.robot} left the hub, robot stopped", flush=True)
    return 0
