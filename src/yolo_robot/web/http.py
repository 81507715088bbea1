"""The one shape of an HTTP error of the panel, the character designer and the hub.

Every refused request answers ``{"error": "what is wrong"}`` with its status (4xx, 503),
sometimes with more fields beside (the designer's ``problems``): a page or a script reads
one key, whoever answered. The WebSocket's replies are the protocol's (`web.protocol`).
"""

from __future__ import annotations

from typing import Any

from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import JSONResponse

__all__ = ["EXCEPTION_HANDLERS", "error_response"]


def error_response(message: str, status: int = 400, **more: Any) -> JSONResponse:
    """``{"error": message, **more}`` with ``status``.

    Args:
        message: what is wrong, in words the page shows as they are.
        status: the HTTP status (400 unless said).
        **more: fields beside ``error`` (the designer's list of ``problems``).
    """
    return JSONResponse({"error": message, **more}, status_code=status)


async def _http_exception(request: Request, exc: Exception) -> JSONResponse:
    """Starlette's own refusals (no such route, a method not allowed) in the same shape."""
    assert isinstance(exc, HTTPException)
    return JSONResponse({"error": exc.detail}, status_code=exc.status_code, headers=exc.headers)


#: For ``Starlette(exception_handlers=...)``: the routes' and static files' 404 and 405.
EXCEPTION_HANDLERS = {HTTPException: _http_exception}
