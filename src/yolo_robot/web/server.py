"""Serve a panel controller over HTTP and WebSocket until Ctrl-C, stopping the robot on exit.

``serve_panel`` is what every panel command calls with its own controller (``sim``,
``run --panel`` for a real robot, ``replay --panel``): it binds the socket, decides whether
a token is needed, prints the URL, opens a browser when one is there, and serves.
"""

from __future__ import annotations

import errno
import os
import secrets
import signal
import socket
import sys
import threading
import webbrowser
from collections.abc import Callable
from types import FrameType
from typing import TYPE_CHECKING, Any

from yolo_robot.errors import YoloError
from yolo_robot.net import LOOPBACK_HOSTS, is_loopback

if TYPE_CHECKING:
    from yolo_robot.web.panel import Panel

__all__ = ["DEFAULT_PORT", "bind", "panel_security", "panel_url", "serve_panel"]

#: The port a panel is served on when none is given.
DEFAULT_PORT = 8765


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
        hint = ""
        if exc.errno == errno.EADDRINUSE:
            hint = (
                f" (another panel or program is using port {port}: stop it, or choose another"
                f" port with --port {port + 1 if 0 < port < 65535 else 8766}, or --port 0 for"
                " any free one)"
            )
        raise YoloError(f"cannot serve on {host}:{port}: {exc.strerror or exc}{hint}") from None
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
    if is_loopback(host):
        return None, (*LOOPBACK_HOSTS, host)
    return secrets.token_urlsafe(18), None


def serve_panel(
    controller: Panel,
    *,
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    open_browser: bool = True,
    title: str = "YOLO",
    on_url: Callable[[str], None] | None = None,
) -> int:
    """Serve the panel for ``controller`` until Ctrl-C; the robot is stopped on exit.

    ``on_url`` is told the panel's address (with its token) once the socket is bound: a
    robot joined to a classroom hub tells the hub, whose tile then links to it."""
    import uvicorn

    from yolo_robot.web.app import create_app

    token, allowed = panel_security(host)
    app = create_app(controller, token=token, allowed_hosts=allowed, title=title)
    sock = bind(host, port)
    url = panel_url(host, sock.getsockname()[1], token)
    print(f"yolo-robot: the panel is at {url}", flush=True)
    if on_url is not None:
        on_url(url)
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
        # Off: the finally below shuts the controller down. With it on, a second Ctrl-C
        # (uvicorn's forced exit) cancels the lifespan task and uvicorn logs that
        # CancelledError as a traceback.
        lifespan="off",
    )
    server = _stopping_server(config, controller)
    if open_browser and _has_browser():
        threading.Timer(0.5, lambda: webbrowser.open(url)).start()
    previous = _catch_stop_signals(server)
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    finally:
        controller.shutdown()
        sock.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    print("yolo-robot: panel stopped, robot stopped", flush=True)
    return 0


def _stopping_server(config: Any, controller: Panel) -> Any:
    """uvicorn's server, but a stop signal stops the robot first, with the signal's name.

    uvicorn handles SIGINT and SIGTERM itself (graceful shutdown, then it raises the signal
    again for the handler that was there before it: ours, which only records it). SIGHUP
    and SIGQUIT would otherwise end the process at once, with the wheels' PWM frozen.
    """
    import uvicorn

    class StoppingServer(uvicorn.Server):
        stop_signal: str | None = None

        def handle_exit(self, sig: int, frame: FrameType | None) -> None:
            if self.stop_signal is None:
                self.stop_signal = signal.Signals(sig).name.lower()
                controller.stop(self.stop_signal)  # never waits: safe in a handler
            super().handle_exit(sig, frame)

    return StoppingServer(config)


def _catch_stop_signals(server: Any) -> dict[int, Any]:
    from yolo_robot.session import STOP_SIGNALS

    if threading.current_thread() is not threading.main_thread():
        return {}
    return {s: signal.signal(s, server.handle_exit) for s in STOP_SIGNALS}
