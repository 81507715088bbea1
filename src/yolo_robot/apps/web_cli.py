"""The ``sim`` command: YOLO in the browser, on the simulated body.

Also ``serve_panel``, which any command (``run --panel`` for a real robot) can call with its
own controller: it binds the socket, decides whether a token is needed, prints the URL,
opens a browser when one is there, and serves until Ctrl-C, stopping the robot on the way out.
"""

from __future__ import annotations

import argparse
import os
import secrets
import socket
import sys
import threading
import webbrowser
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from yolo_robot.web.controller import PanelController

DEFAULT_PORT = 8765


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sim",
        help="play with YOLO in a web browser (the simulator and control panel)",
        description="Serve the web simulator: a play mat with the robot, live state and "
        "controls. Loopback only unless --host is given (then an access token is required).",
    )
    add_panel_arguments(p)
    p.add_argument(
        "--character",
        "-c",
        default="exuberant",
        help="a shipped character name or a .toml file (default: exuberant)",
    )
    p.add_argument("--seed", type=int, default=None, help="random seed (default: random, logged)")
    p.add_argument("--rate", type=float, default=50.0, help="control rate in Hz (default 50)")
    p.add_argument("--shapes-model", default=None, help="a shape model made by 'shapes train'")
    p.add_argument("--log-dir", default=None, help="also write each session's log in this folder")
    p.set_defaults(func=cmd_sim)


def add_panel_arguments(p: argparse.ArgumentParser) -> None:
    """The options every panel command shares (``sim``, ``run --panel``)."""
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1)")
    p.add_argument(
        "--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT}; 0 = any)"
    )
    p.add_argument("--no-browser", action="store_true", help="do not open a web browser")


def cmd_sim(args: argparse.Namespace) -> int:
    from yolo_robot.apps.research_cli import study_info
    from yolo_robot.characters import find_character
    from yolo_robot.shapes import load_recognizer
    from yolo_robot.web.controller import PanelController

    character = find_character(args.character)
    controller = PanelController(
        character,
        recognizer=load_recognizer(args.shapes_model),
        rate=args.rate,
        seed=args.seed,
        log_dir=args.log_dir,
        study=study_info(args),
        fsync=getattr(args, "fsync", None),
    )
    controller.start()
    return serve_panel(controller, host=args.host, port=args.port, open_browser=not args.no_browser)


def _has_browser() -> bool:
    """A graphical browser is likely there (never start a text browser in this terminal)."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def bind(host: str, port: int) -> socket.socket:
    """Bind the listening socket first, so the printed URL has the real port."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    # proto=IPPROTO_TCP matters: asyncio sets TCP_NODELAY on accepted connections only for
    # sockets made with it, and without NODELAY Nagle + delayed ACK add ~40 ms to a frame.
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        from yolo_robot.errors import YoloError

        raise YoloError(f"cannot serve on {host}:{port}: {exc.strerror or exc}") from None
    sock.listen(64)
    return sock


def panel_url(host: str, port: int, token: str | None) -> str:
    shown = "localhost" if host in ("127.0.0.1", "localhost") else host
    if ":" in shown:
        shown = f"[{shown}]"
    if host in ("0.0.0.0", "::"):
        shown = socket.gethostname()
    return f"http://{shown}:{port}/" + (f"?token={token}" if token else "")


def panel_security(host: str) -> tuple[str | None, tuple[str, ...] | None]:
    """(token, allowed Host names) for serving on ``host``.

    On loopback no token is needed, but only loopback Host names are accepted (a DNS-rebinding
    page cannot reach the panel). Beyond loopback a fresh random token is required on every
    request, and any Host is accepted (the robot may be reached by any of its names).
    """
    from yolo_robot.web.app import LOOPBACK_HOSTS, is_loopback

    if is_loopback(host):
        return None, (*LOOPBACK_HOSTS, host)
    return secrets.token_urlsafe(18), None


def serve_panel(
    controller: PanelController,
    *,
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    open_browser: bool = True,
    title: str = "YOLO",
) -> int:
    """Serve the panel for ``controller`` until Ctrl-C; the robot is stopped on exit."""
    import uvicorn

    from yolo_robot.web.app import create_app

    token, allowed = panel_security(host)
    app = create_app(controller, token=token, allowed_hosts=allowed, title=title)
    sock = bind(host, port)
    url = panel_url(host, sock.getsockname()[1], token)
    print(f"yolo-robot: the panel is at {url}", flush=True)
    if token is not None:
        print(
            "yolo-robot: reachable from the network; share the URL (with its token) only "
            "with people allowed to drive the robot",
            flush=True,
        )
    print("yolo-robot: press Ctrl-C to stop", flush=True)
    config = uvicorn.Config(
        app,
        log_level="warning",
        ws="websockets-sansio",
        ws_max_size=1024 * 1024,
        lifespan="on",
    )
    server = uvicorn.Server(config)
    if open_browser and _has_browser():
        threading.Timer(0.5, lambda: webbrowser.open(url)).start()
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    finally:
        controller.shutdown()
        sock.close()
    print("yolo-robot: panel stopped, robot stopped", flush=True)
    return 0
