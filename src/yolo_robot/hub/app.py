"""The classroom panel's ASGI app: the page and a small HTTP API over the collector.

The page never sees the broker or its credentials: it talks HTTP to the hub, and the hub's
server side speaks MQTT. The same loopback/token rules as the single-robot panel apply
(`yolo_robot.web.app.Guard`).
"""

from __future__ import annotations

import asyncio
import contextlib
import math
from collections.abc import Callable, Iterable
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp

from yolo_robot.checks import Invalid, parse_json
from yolo_robot.hub.collector import Collector, CommandRecord
from yolo_robot.hub.topics import HubError, HubNotConnected, check_name
from yolo_robot.net import LOOPBACK_HOSTS
from yolo_robot.web.app import Guard, page_response
from yolo_robot.web.http import EXCEPTION_HANDLERS, error_response

__all__ = ["create_hub_app"]

#: A command's body is ``{"character": NAME}`` or empty: anything much larger is not one.
MAX_BODY_BYTES = 4096
#: The longest ``?wait=`` a command's answer may be held for.
MAX_WAIT_S = 10.0


def _command_json(record: CommandRecord) -> dict[str, Any]:
    # One copy (a single C-level step, so atomic under the GIL) while the command
    # connection's thread may be adding answers: iterating the live dict could fail.
    results = dict(record.results)
    return {
        "cmd_id": record.cmd_id,
        "cmd": record.cmd,
        "targets": list(record.targets),
        "results": {
            name: {**r, "latency_ms": round(r["latency_s"] * 1000, 3)}
            for name, r in results.items()
        },
        "missing": [t for t in record.targets if t not in results],
    }


def create_hub_app(
    collector: Collector,
    *,
    token: str | None = None,
    allowed_hosts: Iterable[str] | None = LOOPBACK_HOSTS,
) -> ASGIApp:
    page = (resources.files("yolo_robot.hub") / "static" / "hub.html").read_text("utf-8")

    async def body_of(request: Request) -> bytes | Response:
        """The request's body, read up to the limit; over it, the 413 to answer."""
        body = b""
        async for chunk in request.stream():
            body += chunk
            if len(body) > MAX_BODY_BYTES:
                return error_response(
                    f"a command's body is at most {MAX_BODY_BYTES} bytes; nothing was sent", 413
                )
        return body

    def wait_of(request: Request) -> float | Response:
        wait = request.query_params.get("wait")
        if not wait:
            return 0.0
        try:
            seconds = float(wait)
        except ValueError:
            seconds = math.nan
        if not seconds >= 0:  # also NaN
            return error_response(f"wait must be 0 to {MAX_WAIT_S:g} seconds; nothing was sent")
        return min(MAX_WAIT_S, seconds)

    async def answered(record: CommandRecord, seconds: float) -> None:
        """Until every robot answered or ``seconds`` passed, holding no thread: a few
        slow ``wait`` requests must never hold up the answer to a STOP ALL."""
        loop = asyncio.get_running_loop()
        done = asyncio.Event()

        def wake() -> None:
            with contextlib.suppress(RuntimeError):  # the server is closing
                loop.call_soon_threadsafe(done.set)

        cancel = collector.when_answered(record, wake)
        try:
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(done.wait(), seconds)
        finally:
            cancel()

    async def finish(
        request: Request, send: Callable[[], CommandRecord], body: bytes | Response = b""
    ) -> Response:
        """Send the command; answer at once, or (``?wait=SECONDS``) when every robot
        answered or time ran out. Everything is checked first, so that a refused request
        sends nothing: no broker 503; a bad name or ``wait`` 400; a body over the limit
        413."""
        if isinstance(body, Response):
            return body
        seconds = wait_of(request)
        if isinstance(seconds, Response):
            return seconds
        try:
            record = send()
        except HubNotConnected as exc:
            return error_response(str(exc), 503)
        except HubError as exc:
            return error_response(str(exc))
        if seconds:
            await answered(record, seconds)
        return JSONResponse(_command_json(record))

    def character_of(body: bytes) -> str | Response:
        """The ``character`` of a JSON body, or the error to answer."""
        usage = 'send JSON: {"character": NAME}'
        try:
            data = parse_json(body)
        except Invalid as exc:
            return error_response(f"{usage} ({exc})")
        character = data.get("character") if isinstance(data, dict) else None
        if not isinstance(character, str) or not character:
            return error_response(usage)
        return character

    async def index(request: Request) -> Response:
        return page_response(page, token)

    async def robots(request: Request) -> Response:
        return JSONResponse(collector.robots_list())

    async def stop_all(request: Request) -> Response:
        return await finish(request, collector.stop_all, await body_of(request))

    async def robot_command(request: Request) -> Response:
        name = request.path_params["name"]
        action = request.path_params["action"]
        try:
            check_name(name)
        except HubError as exc:
            return error_response(str(exc))
        if action not in ("stop", "start", "character", "lock", "unlock"):
            return error_response(f"unknown action {action!r}", 404)
        body = await body_of(request)
        args: dict[str, Any] = {}
        if action == "character" and not isinstance(body, Response):
            character = character_of(body)
            if isinstance(character, Response):
                return character
            args["character"] = character
        return await finish(request, lambda: collector.send(action, robot=name, **args), body)

    async def group_stop(request: Request) -> Response:
        group = request.path_params["group"]
        body = await body_of(request)
        return await finish(request, lambda: collector.send("stop", group=group), body)

    async def command(request: Request) -> Response:
        record = collector.commands.get(request.path_params["cmd_id"])
        if record is None:
            return error_response("no such command", 404)
        return JSONResponse(_command_json(record))

    async def logs(request: Request) -> Response:
        name = request.path_params["name"]
        try:
            check_name(name)
        except HubError as exc:
            return error_response(str(exc))
        return JSONResponse(collector.store.sessions(name))

    async def log_file(request: Request) -> Response:
        name, session = request.path_params["name"], request.path_params["session"]
        try:
            path = collector.log_path(name, session)
        except HubError as exc:
            return error_response(str(exc))
        if not path.is_file():
            return error_response("no such log", 404)
        return FileResponse(
            path,
            media_type="application/x-ndjson",
            filename=f"{name}-{session}.jsonl",
        )

    static = StaticFiles(packages=[("yolo_robot.hub", "static")])
    # The robot panel's plain words (phases, behaviours, states): one source for both pages.
    words = resources.files("yolo_robot.web") / "static" / "words.js"
    words_js = words.read_text("utf-8")

    async def words_file(request: Request) -> Response:
        return Response(words_js, media_type="text/javascript")

    app = Starlette(
        routes=[
            Route("/", index),
            Route("/api/robots", robots),
            Route("/api/stop-all", stop_all, methods=["POST"]),
            Route("/api/robots/{name}/logs", logs),
            Route("/api/robots/{name}/logs/{session}.jsonl", log_file),
            Route("/api/robots/{name}/{action}", robot_command, methods=["POST"]),
            Route("/api/groups/{group}/stop", group_stop, methods=["POST"]),
            Route("/api/commands/{cmd_id}", command),
            Route("/static/words.js", words_file),
            Mount("/static", static, name="static"),
        ],
        exception_handlers=EXCEPTION_HANDLERS,
    )
    return Guard(app, token, allowed_hosts)
