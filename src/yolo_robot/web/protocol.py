"""The messages the page may send, and their strict validation.

Every message is a JSON object with a ``type`` and exactly the fields of that type (plus an
optional ``id`` the reply echoes). Anything else — not JSON, unknown type, missing, extra or
mistyped fields, absurd numbers, huge strings — is refused with one error message back, and
nothing reaches the session. Names the page sends are looked up in fixed tables by the
panel, never used as file paths.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

from yolo_robot.checks import Invalid, boolean, number, parse_json, show, text
from yolo_robot.errors import ProtocolError, YoloError
from yolo_robot.web.panel import MAX_UPLOAD_BYTES, Panel, StudyCodes

__all__ = ["INLINE", "MAX_MESSAGE_BYTES", "Command", "ProtocolError", "handle", "parse_message"]

#: Largest message accepted (an upload with JSON escaping fits; more is refused unread).
MAX_MESSAGE_BYTES = 4 * MAX_UPLOAD_BYTES + 4096
MAX_NAME = 100


_number = number(what="a finite number")
_bool = boolean
_name = text(MAX_NAME, non_empty=True)
_upload_text = text(MAX_UPLOAD_BYTES)


def _text(v: Any) -> str:
    if isinstance(v, str) and len(v) > MAX_UPLOAD_BYTES:
        raise Invalid(f"is larger than {MAX_UPLOAD_BYTES // 1024} KiB")
    return _upload_text(v)


_raw_code = text(40)


def _code(v: Any) -> str:
    """A study code as typed ("" for none); the controller checks it is a safe code."""
    return _raw_code(v).strip()


Field = Callable[[Any], Any]

#: type → {field: parser}; every field is required, no other field is allowed.
SCHEMA: Mapping[str, Mapping[str, Field]] = {
    "hold": {},
    "release": {},
    "move": {"dx": _number, "dy": _number},
    "start": {},
    "stop": {},
    "speed": {"value": _number},
    "pause": {"paused": _bool},
    "character": {"name": _name},
    "upload": {"filename": _name, "text": _text},
    "play": {"behavior": _name},
    "study": {f.name: _code for f in fields(StudyCodes)},
    "ping": {},
}
#: Commands that only queue a call for the session's loop (the hand) or do nothing: the
#: event loop does them itself, at once, instead of handing each to a worker thread.
INLINE = frozenset({"hold", "release", "move", "ping"})


@dataclass(frozen=True)
class Command:
    type: str
    args: dict[str, Any]
    id: int | str | None = None


def parse_message(raw: str | bytes) -> Command:
    """Validate one message from the page; raise ProtocolError saying what is wrong."""
    if len(raw) > MAX_MESSAGE_BYTES:
        raise ProtocolError(f"message larger than {MAX_MESSAGE_BYTES} bytes")
    try:
        data = parse_json(raw)
    except Invalid as exc:
        message = str(exc)
        if message.startswith("not JSON"):
            message = "not a JSON message" + message[len("not JSON") :]
        raise ProtocolError(message) from None
    if not isinstance(data, dict):
        raise ProtocolError("a message must be a JSON object")
    kind = data.get("type")
    if not isinstance(kind, str) or kind not in SCHEMA:
        raise ProtocolError(
            f"unknown message type {show(kind, 40)}: use one of {', '.join(SCHEMA)}"
        )
    ident = data.get("id")
    if ident is not None and (
        isinstance(ident, bool)
        or not isinstance(ident, int | str)
        or (isinstance(ident, str) and len(ident) > 64)
    ):
        raise ProtocolError("id must be a number or a short string", kind)
    fields = SCHEMA[kind]
    extra = sorted(set(data) - set(fields) - {"type", "id"})
    if extra:
        shown = ", ".join(show(e, 40)[1:-1] for e in extra[:5])
        raise ProtocolError(f"{kind}: unexpected field(s) {shown}", kind)
    args: dict[str, Any] = {}
    for key, parse in fields.items():
        if key not in data:
            raise ProtocolError(f"{kind}: missing field {key!r}", kind)
        try:
            args[key] = parse(data[key])
        except (Invalid, ProtocolError) as exc:
            raise ProtocolError(f"{kind}.{key}: {exc}", kind) from None
    return Command(kind, args, ident)


def handle(controller: Panel, command: Command, holder: object = None) -> dict[str, Any]:
    """Do one valid command; the reply for the page (``ok``, or an ``error`` it can show).
    ``holder`` is who sent it (a page's connection): a ``hold`` is that page's."""
    a = command.args
    extra: dict[str, Any] = {}
    try:
        match command.type:
            case "hold":
                controller.hold(holder)
            case "release":
                controller.release()
            case "move":
                controller.move(a["dx"], a["dy"])
            case "start":
                controller.start()
            case "stop":
                controller.stop()
            case "speed":
                controller.set_speed(a["value"])
            case "pause":
                controller.set_paused(a["paused"])
            case "character":
                controller.choose_character(a["name"])
            case "upload":
                extra["character"] = controller.upload_character(a["text"], a["filename"]).name
            case "play":
                controller.play(a["behavior"])
            case "study":
                controller.set_study(StudyCodes(**a))
            case "ping":
                pass
    except YoloError as exc:  # PanelError, and any project error a handler lets through
        return error_reply(str(exc), command.type, command.id)
    return {"type": "ok", "request": command.type, "id": command.id, **extra}


def error_reply(
    message: str, request: str | None = None, ident: int | str | None = None
) -> dict[str, Any]:
    return {"type": "error", "request": request, "id": ident, "message": message}
