"""Conditional GETs: an ``ETag`` on a JSON body, 304 when the client has it.

The tag is a hash of the body itself, so it changes exactly when the answer
does; the query still runs, but a polling client that already holds the
answer receives no body. ``Cache-Control: private, no-cache`` makes browsers
keep the answer and revalidate it at every request.

A sync route that answers with :func:`etagged_model` also encodes its answer
in its own thread: FastAPI validates a returned object against the route's
``response_model`` in a second thread-pool hop, which a ``Response`` skips.
"""

from __future__ import annotations

import hashlib
from typing import Any

from fastapi import Request, Response, status
from pydantic import TypeAdapter


def etagged(request: Request, body: bytes, media_type: str = "application/json"):
    """``body`` with its ``ETag``, or an empty 304 if ``If-None-Match`` has it."""
    tag = f'"{hashlib.blake2b(body, digest_size=16).hexdigest()}"'
    headers = {"ETag": tag, "Cache-Control": "private, no-cache"}
    sent = request.headers.get("if-none-match", "")
    if tag in (t.strip().removeprefix("W/") for t in sent.split(",")):
        return Response(status_code=status.HTTP_304_NOT_MODIFIED, headers=headers)
    return Response(content=body, media_type=media_type, headers=headers)


def etagged_model(request: Request, adapter: TypeAdapter, value: Any) -> Response:
    """``value`` (a model, or ORM rows read by attribute) checked and encoded
    by ``adapter`` as FastAPI encodes a ``response_model``, with its ``ETag``."""
    checked = adapter.validate_python(value, from_attributes=True)
    return etagged(request, adapter.dump_json(checked, by_alias=True))
