"""The ASGI app of the panel: the page, a small HTTP API and the state WebSocket.

``create_app(controller)`` works for any controller, so the simulator (``yolo-robot sim``)
and a real robot's panel (``yolo-robot run --panel``) serve the same page.

Each WebSocket has a sender task that streams the controller's latest snapshot at a fixed
frame rate. It only ever reads the newest snapshot, so a slow client skips frames instead
of queueing them, and the session thread never waits for any client.
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import logging
from collections.abc import AsyncIterator, Iterable
from contextlib import asynccontextmanager
from http.cookies import SimpleCookie
from importlib import resources
from typing import Any
from urllib.parse import parse_qs, urlsplit

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from yolo_robot.checks import show
from yolo_robot.errors import PanelError
from yolo_robot.net import LOOPBACK_HOSTS
from yolo_robot.web.design_app import design_routes
from yolo_robot.web.http import EXCEPTION_HANDLERS, error_response
from yolo_robot.web.panel import Panel
from yolo_robot.web.protocol import (
    INLINE,
    Command,
    ProtocolError,
    error_reply,
    handle,
    parse_message,
)

_LOG = logging.getLogger("yolo_robot.web")

__all__ = ["DEFAULT_FRAME_RATE", "TOKEN_COOKIE", "create_app"]

#: State frames per second sent to each page (the control loop runs at its own rate).
DEFAULT_FRAME_RATE = 60.0
#: When nothing changes (stopped, paused), a frame this often keeps the page's clock honest.
HEARTBEAT_SECONDS = 0.5
TOKEN_COOKIE = "yolo_token"
#: Events a newly connected page gets from before it connected.
BACKLOG_EVENTS = 200


def _host_name(host_header: str) -> str:
    """The host of a Host header or URL netloc, without port; IPv6 without brackets."""
    h = host_header.strip().lower()
    if h.startswith("["):
        return h[1 : h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


class Guard:
    """Checks every HTTP request and WebSocket before the app sees it.

    - Host must be one we serve under (stops DNS-rebinding pages from reaching a loopback
      panel);
    - a WebSocket or a state-changing request from another origin is refused (WebSockets
      have no same-origin rule of their own, so any web page could otherwise drive the robot);
    - with a token, each request carries it (``?token=`` or the cookie set by the page).
    """

    def __init__(
        self, app: ASGIApp, token: str | None, allowed_hosts: Iterable[str] | None
    ) -> None:
        self.app = app
        self.token = token
        self.allowed = None if allowed_hosts is None else {h.lower() for h in allowed_hosts}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1"): v.decode("latin-1") for k, v in scope["headers"]}
        problem = self._problem(scope, headers)
        if problem is None:
            await self.app(scope, receive, send)
        elif scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 1008, "reason": problem})
        else:
            await error_response(problem, 403)(scope, receive, send)

    def _problem(self, scope: Scope, headers: dict[str, str]) -> str | None:
        host = headers.get("host", "")
        if self.allowed is not None and _host_name(host) not in self.allowed:
            return "unknown host"
        origin = headers.get("origin")
        unsafe = scope["type"] == "websocket" or scope.get("method") not in ("GET", "HEAD")
        if unsafe and origin is not None and urlsplit(origin).netloc.lower() != host.lower():
            return "cross-origin request refused"
        if self.token is not None and not self._has_token(scope, headers):
            return "access token missing or wrong: open the URL printed by the server"
        return None

    def _has_token(self, scope: Scope, headers: dict[str, str]) -> bool:
        assert self.token is not None
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        candidates = list(query.get("token", []))
        if "cookie" in headers:
            cookie: SimpleCookie = SimpleCookie()
            with contextlib.suppress(Exception):  # a malformed cookie is just no token
                cookie.load(headers["cookie"])
            if TOKEN_COOKIE in cookie:
                candidates.append(cookie[TOKEN_COOKIE].value)
        return any(hmac.compare_digest(c.encode(), self.token.encode()) for c in candidates)


def _index_html() -> str:
    return (resources.files("yolo_robot.web") / "static" / "index.html").read_text("utf-8")


def create_app(
    controller: Panel,
    *,
    token: str | None = None,
    allowed_hosts: Iterable[str] | None = LOOPBACK_HOSTS,
    frame_rate: float = DEFAULT_FRAME_RATE,
    title: str = "YOLO",
) -> ASGIApp:
    """The panel app for one controller.

    ``allowed_hosts=None`` accepts any Host header (only sensible with a token);
    ``token`` is required on every request when given.
    """
    if not frame_rate > 0:
        raise ValueError("frame rate must be > 0")
    page = _index_html().replace("{{title}}", title)

    async def index(request: Request) -> Response:
        return page_response(page, token)

    async def state(request: Request) -> Response:
        return JSONResponse(controller.snapshot())

    async def config(request: Request) -> Response:
        return JSONResponse(controller.config())

    async def log(request: Request) -> Response:
        return Response(
            controller.log_jsonl(),
            media_type="application/x-ndjson",
            headers=_attachment(controller.character.name),
        )

    async def sessions(request: Request) -> Response:
        return JSONResponse(controller.sessions())

    async def session_log(request: Request) -> Response:
        try:
            character, data = await asyncio.to_thread(
                controller.session_log, str(request.path_params["id"])
            )
        except PanelError as exc:
            return error_response(str(exc), 404)
        return Response(
            data,
            media_type="application/x-ndjson",
            headers=_attachment(character, request.path_params["id"]),
        )

    async def stop(request: Request) -> Response:
        controller.stop()
        return JSONResponse({"type": "ok", "request": "stop"})

    async def ws(websocket: WebSocket) -> None:
        await websocket.accept()
        replies: asyncio.Queue[dict[str, Any]] = asyncio.Queue(maxsize=256)
        loop = asyncio.get_running_loop()
        woken = asyncio.Event()

        def wake() -> None:  # session thread: only schedules, never waits
            loop.call_soon_threadsafe(woken.set)

        controller.wakers.append(wake)
        sender = asyncio.create_task(_stream(websocket, controller, replies, frame_rate, woken))
        try:
            while True:
                message = await websocket.receive()
                if message["type"] == "websocket.disconnect":
                    break
                raw = message.get("text")
                if raw is None:
                    raw = message.get("bytes") or b""
                try:
                    command = parse_message(raw)
                except ProtocolError as exc:
                    reply = error_reply(str(exc), exc.request)
                else:
                    reply = await _handle_safely(controller, command, websocket)
                with contextlib.suppress(asyncio.QueueFull):  # a flooding client loses replies
                    replies.put_nowait(reply)
        except WebSocketDisconnect:
            pass
        finally:
            controller.wakers.remove(wake)
            # The hand knows whether this page holds the robot: if it does, it lets go.
            with contextlib.suppress(Exception):  # the session may be gone already
                controller.let_go(websocket)
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender

    @asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        yield
        await asyncio.to_thread(controller.shutdown)

    static = StaticFiles(packages=[("yolo_robot.web", "static")])
    app = Starlette(
        routes=[
            Route("/", index),
            Route("/api/state", state),
            Route("/api/config", config),
            Route("/api/log", log),
            Route("/api/sessions", sessions),
            Route("/api/sessions/{id}/log", session_log),
            Route("/api/stop", stop, methods=["POST"]),
            *design_routes(controller, lambda html: page_response(html, token), title),
            WebSocketRoute("/ws", ws),
            Mount("/static", static, name="static"),
        ],
        lifespan=lifespan,
        exception_handlers=EXCEPTION_HANDLERS,
    )
    return Guard(app, token, allowed_hosts)


def _attachment(character: str, session_id: str = "") -> dict[str, str]:
    """A download's header: ``yolo-<character>[-<session id>].jsonl``, safe characters only."""
    name = "".join(c if c.isalnum() else "-" for c in f"{character}-{session_id}".lower())
    return {"Content-Disposition": f'attachment; filename="yolo-{name.strip("-")}.jsonl"'}


async def _handle_safely(
    controller: Panel, command: Command, holder: object = None
) -> dict[str, Any]:
    """``handle`` here for the cheap commands (`INLINE`), else in a worker thread (a
    restart may join the old session thread); a handler that fails gets one error reply
    and one log line (no traceback), and the page's connection stays open (docs/web.md)."""
    try:
        if command.type in INLINE:  # the hand's commands: ``holder`` names the page
            return handle(controller, command, holder)
        return await asyncio.to_thread(handle, controller, command)
    except Exception as exc:  # noqa: BLE001 - one bad message must not drop the page
        _LOG.error(
            "web: the %r message failed (%s: %s); replied with an error, connection kept",
            command.type,
            type(exc).__name__,
            show(str(exc), 200),
        )
        return error_reply(
            f"{command.type}: could not be done ({type(exc).__name__}); see the server log",
            command.type,
            command.id,
        )


def _security_headers() -> dict[str, str]:
    return {
        "Content-Security-Policy": "default-src 'self'; connect-src 'self'; img-src 'self' data:;"
        " style-src 'self'; script-src 'self'; frame-ancestors 'none'",
        "X-Content-Type-Options": "nosniff",
        "Referrer-Policy": "no-referrer",
    }


def page_response(page: str, token: str | None) -> HTMLResponse:
    """A page with the panel's security headers, and the token as a cookie for the page's
    later requests: one place for the single-robot panel and the classroom hub."""
    response = HTMLResponse(page, headers=_security_headers())
    if token is not None:
        response.set_cookie(TOKEN_COOKIE, token, httponly=True, samesite="strict")
    return response


async def _stream(
    websocket: WebSocket,
    controller: Panel,
    replies: asyncio.Queue[dict[str, Any]],
    frame_rate: float,
    woken: asyncio.Event,
) -> None:
    """Send replies as they come and a state frame every period when something changed.

    ``woken`` is set when a touch or a new behaviour happened: that frame goes out at once
    instead of at the next period, which is what makes touch → white light quick.
    """
    loop = asyncio.get_running_loop()
    period = 1.0 / frame_rate
    config_version = -1
    generation = -1
    trail_index = 0
    event_seq = max(0, controller.event_seq - BACKLOG_EVENTS)
    snap_seq = -1
    last_sent = 0.0
    due = loop.time()
    while True:
        wait = due - loop.time()
        if wait > 0 and not woken.is_set():
            reply = await _next_reply(replies, woken, wait)
            if reply is not None:
                await websocket.send_text(json.dumps(reply))
                continue
        woken.clear()
        now = loop.time()
        due = max(due + period, now)
        if controller.config_version != config_version:
            config = controller.config()
            config_version = config["version"]
            await websocket.send_text(json.dumps({"type": "config", **config}))
        snap = controller.snapshot()
        reset = snap["generation"] != generation
        if reset:
            generation = snap["generation"]
            trail_index = 0
        trail = controller.trail_since(generation, trail_index)
        trail_index += len(trail)
        events, event_seq = controller.events_since(event_seq)
        unchanged = snap["seq"] == snap_seq and not trail and not events and not reset
        if unchanged and now - last_sent < HEARTBEAT_SECONDS:
            continue
        snap_seq = snap["seq"]
        last_sent = now
        frame = {"type": "state", **snap, "reset": reset, "trail": trail, "events": events}
        await websocket.send_text(json.dumps(frame))


async def _next_reply(
    replies: asyncio.Queue[dict[str, Any]], woken: asyncio.Event, timeout: float
) -> dict[str, Any] | None:
    """A reply if one comes within ``timeout``; None on timeout or when woken first."""
    getter = asyncio.ensure_future(replies.get())
    waker = asyncio.ensure_future(woken.wait())
    try:
        await asyncio.wait({getter, waker}, timeout=timeout, return_when="FIRST_COMPLETED")
    finally:
        # Not awaited: awaiting here could swallow a cancellation of this task. A cancelled
        # Queue.get leaves its item in the queue, so no reply is lost.
        waker.cancel()
        if not getter.done():
            getter.cancel()
    return getter.result() if getter.done() and not getter.cancelled() else None
