"""ASGI guards in front of every route: security headers, body limits, auth first.

:class:`SecurityHeaders` adds ``X-Content-Type-Options``, ``Referrer-Policy``,
frame protection (same origin only, so the dashboard still embeds the
replay viewer) and the Content-Security-Policy (:mod:`pcail_service.csp`) to every
response, and ``Strict-Transport-Security`` to those served over HTTPS
(``PCAIL_HSTS_SECONDS``; behind a proxy, the scheme its ``X-Forwarded-Proto``
gives when uvicorn trusts it, see docs/deploy.md).

:class:`RequestGuard` bounds what a request may make the service read:

- a query string with a NUL byte is a 400 (PostgreSQL refuses NUL in text);
- a sign-in from an address that is locked out is a 429 before its body
  (the credentials) is read;
- a request with a body to any route but login must carry a valid token
  (bearer header or session cookie), checked before one byte is read;
- the body is limited by the bytes actually received, chunked or not: a
  declared ``Content-Length`` over the limit is refused at once, a body that
  grows past it is cut off with a 413. Uploads get ``max_upload_mb``, every
  other route ``max_json_kb``.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable

from fastapi import HTTPException
from starlette.concurrency import run_in_threadpool
from starlette.responses import JSONResponse
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from pcail_service import csp
from pcail_service.settings import Settings

SECURITY_HEADERS = (
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"same-origin"),
    (b"x-frame-options", b"SAMEORIGIN"),
    (b"content-security-policy", csp.DASHBOARD.encode()),
    (b"cross-origin-opener-policy", b"same-origin"),
)
"""Headers every response carries (unless a route set them itself)."""
UPLOAD_PATHS = ("/api/v1/datasets/upload",)
"""Routes whose bodies may be as large as ``max_upload_mb``."""
ANONYMOUS_WRITES = ("/api/v1/auth/login", "/api/v1/auth/session")
"""Routes that take a body without a token (the body is the credentials)."""
UNAUTHENTICATED = "missing, invalid or expired token"
_BODY_METHODS = {"POST", "PUT", "PATCH", "DELETE"}


class BodyTooLarge(HTTPException):
    """Raised from ``receive`` when a body grows past its limit (answered 413)."""

    def __init__(self, limit: int) -> None:
        super().__init__(413, f"request body over the limit of {limit} bytes")


class SecurityHeaders:
    """Adds :data:`SECURITY_HEADERS` to every HTTP response, and HSTS over HTTPS."""

    def __init__(self, app: ASGIApp, hsts_seconds: int = 0) -> None:
        self.app = app
        self.hsts = f"max-age={hsts_seconds}".encode() if hsts_seconds > 0 else None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        extra = list(SECURITY_HEADERS)
        if self.hsts is not None and scope.get("scheme") == "https":
            extra.append((b"strict-transport-security", self.hsts))

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", []))
                present = {k.lower() for k, _ in headers}
                headers += [(k, v) for k, v in extra if k not in present]
                message["headers"] = headers
            await send(message)

        await self.app(scope, receive, send_with_headers)


TokenCheck = Callable[[Scope], Awaitable[bool]]


class RequestGuard:
    """Refuses NUL query strings, anonymous bodies and bodies over their limit."""

    def __init__(
        self,
        app: ASGIApp,
        settings: Settings,
        authorized: TokenCheck,
        locked: Callable[[str], int] | None = None,
    ):
        self.app = app
        self.locked = locked
        self.upload_limit = int(settings.max_upload_mb * 2**20)
        self.json_limit = int(settings.max_json_kb * 2**10)
        self.authorized = authorized

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        if b"\x00" in scope.get("query_string", b"") or b"%00" in scope.get(
            "query_string", b""
        ):
            await _answer(scope, receive, send, 400, "NUL bytes are not allowed")
            return
        path: str = scope["path"]
        headers = dict(scope.get("headers", []))
        has_body = scope["method"] in _BODY_METHODS and (
            headers.get(b"content-length", b"0") not in (b"0", b"")
            or b"transfer-encoding" in headers
        )
        if path in ANONYMOUS_WRITES and self.locked is not None:
            client = scope.get("client") or ("?", 0)
            wait = self.locked(client[0])
            if wait:
                await _answer(
                    scope,
                    receive,
                    send,
                    429,
                    f"too many login attempts; try again in {wait} s",
                    {"Retry-After": str(wait)},
                )
                return
        needs_token = (
            has_body and path.startswith("/api/") and path not in ANONYMOUS_WRITES
        )
        if needs_token and not await self.authorized(scope):
            await _answer(scope, receive, send, 401, UNAUTHENTICATED)
            return
        limit = self.upload_limit if path in UPLOAD_PATHS else self.json_limit
        declared = headers.get(b"content-length", b"")
        if declared.isdigit() and int(declared) > limit:
            await _answer(
                scope,
                receive,
                send,
                413,
                f"request body is {int(declared)} bytes; the limit is {limit}",
            )
            return
        await self.app(scope, _counting(receive, limit), send)


def _counting(receive: Receive, limit: int) -> Receive:
    received = 0

    async def counted() -> Message:
        nonlocal received
        message = await receive()
        if message["type"] == "http.request":
            received += len(message.get("body", b""))
            if received > limit:
                raise BodyTooLarge(limit)
        return message

    return counted


async def _answer(
    scope: Scope,
    receive: Receive,
    send: Send,
    code: int,
    detail: str,
    headers: dict[str, str] | None = None,
) -> None:
    headers = dict(headers or {})
    if code == 401:
        headers["WWW-Authenticate"] = "Bearer"
    # The body is never read: the connection is closed after the answer.
    headers["Connection"] = "close"
    await JSONResponse({"detail": detail}, status_code=code, headers=headers)(
        scope, receive, send
    )


def token_check(settings: Settings) -> TokenCheck:
    """Whether a request carries a valid token (header or cookie), from the DB."""
    from pcail_service.crud import lookup_user
    from pcail_service.db import session_factory
    from pcail_service.deps import token_of_headers

    factory = session_factory(settings.sqlalchemy_url)

    def valid(token: str) -> bool:
        with factory() as session:
            return lookup_user(session, token) is not None

    async def check(scope: Scope) -> bool:
        token = token_of_headers(dict(scope.get("headers", [])))
        return token is not None and await run_in_threadpool(valid, token)

    return check
