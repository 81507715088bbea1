"""The designer's page and HTTP API, mounted in the panel app (under its Guard: the same
host, origin and token rules as every other control).

Every request body is one JSON object with exactly the fields of its route; anything else
is refused with a 400 and a message saying what is wrong, and nothing is applied.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Awaitable, Callable
from importlib import resources
from typing import Any

from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from yolo_robot.characters.loader import (
    behavior_from_table,
    character_file_name,
    characters_dir,
    list_characters,
)
from yolo_robot.characters.slots import character_json_schema
from yolo_robot.checks import Invalid, parse_json, show, text
from yolo_robot.errors import CharacterError, PanelError
from yolo_robot.web import design
from yolo_robot.web.http import error_response
from yolo_robot.web.panel import MAX_UPLOAD_BYTES, Panel
from yolo_robot.web.snapshot import seconds_or_none

__all__ = ["MAX_BODY_BYTES", "design_routes"]

#: Largest request body: a draft is a character file's data, as large as an upload may be.
MAX_BODY_BYTES = 4 * MAX_UPLOAD_BYTES
_PATH = text(200, non_empty=True)
_TEXT = text(MAX_UPLOAD_BYTES)

#: route → its body's fields, each required (a draft is checked by the loader, not here).
BODIES: dict[str, dict[str, Callable[[Any], Any]]] = {
    "check": {"draft": lambda v: v},
    "preview": {"draft": lambda v: v},
    "use": {"draft": lambda v: v},
    "save": {"draft": lambda v: v},
    "open": {"text": _TEXT},
    "try": {"path": _PATH, "behaviour": lambda v: v},
}


async def _body(request: Request, route: str) -> dict[str, Any]:
    raw = await request.body()
    if len(raw) > MAX_BODY_BYTES:
        raise Invalid(f"the request is larger than {MAX_BODY_BYTES // 1024} KiB")
    data = parse_json(raw)
    if not isinstance(data, dict):
        raise Invalid("the request must be a JSON object")
    fields = BODIES[route]
    extra = sorted(set(data) - set(fields))
    if extra:
        raise Invalid(f"unexpected field(s) {', '.join(show(e, 40) for e in extra[:5])}")
    out = {}
    for key, parse in fields.items():
        if key not in data:
            raise Invalid(f"missing field {key!r}")
        try:
            out[key] = parse(data[key])
        except Invalid as exc:
            raise Invalid(f"{key}: {exc}") from None
    return out


def designer_html() -> str:
    return (resources.files("yolo_robot.web") / "static" / "designer.html").read_text("utf-8")


def design_routes(controller: Panel, page: Callable[[str], Response], title: str) -> list[Route]:
    """The routes: ``/design`` (the page) and ``/api/design/...``."""
    html = designer_html().replace("{{title}}", title)

    async def designer(request: Request) -> Response:
        return page(html)

    async def schema(request: Request) -> Response:
        return JSONResponse(
            {
                "schema": character_json_schema(),
                "characters": list_characters(),
                "folder": characters_dir() is not None,
                "simulated": controller.simulated,
                "max_body_bytes": MAX_BODY_BYTES,
            }
        )

    async def start(request: Request) -> Response:
        name = request.query_params.get("name", "")
        try:
            return JSONResponse({"draft": design.start_data(name)})
        except PanelError as exc:
            return error_response(str(exc), 404)
        except CharacterError as exc:  # a file of the characters folder cannot be read
            return error_response(str(exc), 409)

    def post(route: str, work: Callable[[dict[str, Any]], Any]) -> Callable[..., Awaitable[Any]]:
        async def handler(request: Request) -> Response:
            try:
                body = await _body(request, route)
            except Invalid as exc:
                return error_response(f"{route}: {exc}")
            try:
                # a worker thread: a preview runs a whole story, a use restarts a session
                result = await asyncio.to_thread(work, body)
            except PanelError as exc:
                return error_response(str(exc), 409)
            except CharacterError as exc:
                problems = [design.split_problem(p) for p in exc.problems]
                return error_response("the draft has problems", 422, problems=problems)
            return JSONResponse(result)

        return handler

    def check(body: dict[str, Any]) -> Any:
        return design.draft_report(body["draft"])

    previewing = threading.Lock()

    def preview(body: dict[str, Any]) -> Any:
        character, _ = design.load_draft(body["draft"])
        # one at a time: a preview is a whole story's ticks, and a robot's loop shares the CPU
        if not previewing.acquire(blocking=False):
            raise PanelError("a preview is being played already: try again in a moment")
        try:
            return design.preview(character)
        finally:
            previewing.release()

    def use(body: dict[str, Any]) -> Any:
        character, toml = design.load_draft(body["draft"])
        name = character_file_name(character.name) + ".toml"
        controller.upload_character(toml, name)
        return {"using": character.name}

    def save(body: dict[str, Any]) -> Any:
        path = design.save_draft(body["draft"])
        controller.characters_changed()
        return {"saved": path.stem, "characters": list_characters()}

    def open_file(body: dict[str, Any]) -> Any:
        return {"draft": design.open_text(body["text"])}

    def try_it(body: dict[str, Any]) -> Any:
        behavior = behavior_from_table(body["behaviour"], body["path"], "designer.try")
        if behavior.is_empty:
            raise PanelError(f"{body['path']}: nothing to play (no light, no move)")
        controller.try_behavior(behavior)
        return {"playing": body["path"], "seconds": seconds_or_none(behavior.total_duration)}

    return [
        Route("/design", designer),
        Route("/api/design/schema", schema),
        Route("/api/design/start", start),
        Route("/api/design/check", post("check", check), methods=["POST"]),
        Route("/api/design/preview", post("preview", preview), methods=["POST"]),
        Route("/api/design/use", post("use", use), methods=["POST"]),
        Route("/api/design/save", post("save", save), methods=["POST"]),
        Route("/api/design/open", post("open", open_file), methods=["POST"]),
        Route("/api/design/try", post("try", try_it), methods=["POST"]),
    ]
