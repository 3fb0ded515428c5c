"""FastAPI dependencies: settings, a database session, the caller and their role,
the app's artifact store, run queue, stream limits and series cache, and the
run of a path.

Routes take what the app holds through these (``ArtifactsDep``, ``QueueDep``,
``SettingsDep``...), never from ``request.app.state``.
"""

from __future__ import annotations

import hmac
from collections.abc import AsyncIterator, Awaitable, Callable, Mapping
from http.cookies import CookieError, SimpleCookie
from typing import Annotated
from urllib.parse import urlsplit

from fastapi import Depends, HTTPException, Path, Query, Request, status
from fastapi.requests import HTTPConnection
from fastapi.security import OAuth2PasswordBearer
from sqlalchemy import event, select
from sqlalchemy.orm import Session, joinedload, lazyload
from starlette.concurrency import run_in_threadpool

from pcail_service import crud
from pcail_service.artifacts import ArtifactStore
from pcail_service.crud import checked_token, lookup_user
from pcail_service.db import request_session_factory, session_factory
from pcail_service.models import Role, Rollout, Run, User
from pcail_service.queue import RunQueue
from pcail_service.ratelimit import LoginLimiter
from pcail_service.run_feed import RunFeeds
from pcail_service.security import token_hash
from pcail_service.series_cache import SeriesCache
from pcail_service.settings import Settings
from pcail_service.streams import StreamCaller, StreamSlots
from pcail_service.trusted_tokens import TrustedTokens

oauth2 = OAuth2PasswordBearer(tokenUrl="/api/v1/auth/login", auto_error=False)


async def get_settings_dep(connection: HTTPConnection) -> Settings:
    """The settings the app was made with (for requests and websockets)."""
    return connection.app.state.settings


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]


READ_ONLY_METHODS = frozenset({"GET", "HEAD"})
"""Methods whose requests get a session in autocommit
(:func:`pcail_service.db.request_session_factory`)."""


async def get_db(
    connection: HTTPConnection, settings: SettingsDep
) -> AsyncIterator[Session]:
    """A session for one request, on the request engine; the route commits
    what it changes. It is made on the event loop (a session connects when
    first used). A GET or HEAD gets one in autocommit (no transaction to
    begin and end), so closing it hands its connection back without a word
    to the database and is done on the loop; a write's session is closed in
    the thread pool (closing rolls back what it left uncommitted). Once a
    write commits, before it answers, the process trusts no token it checked
    before (the write may have revoked one: :mod:`pcail_service.trusted_tokens`).
    At most
    ``db_pool_size`` requests of a process hold a session at once
    (``app.state.db_permits``); the others wait on the event loop, not in
    a thread, so the pool always has a connection for those admitted."""
    reads = connection.scope.get("method") in READ_ONLY_METHODS
    async with connection.app.state.db_permits:
        session = request_session_factory(settings.sqlalchemy_url, reads)()
        if not reads:
            trusted: TrustedTokens = connection.app.state.trusted_tokens
            event.listen(session, "after_commit", lambda _: trusted.forget_all())
        try:
            yield session
        finally:
            if reads:
                session.close()
            else:
                await run_in_threadpool(session.close)


SessionDep = Annotated[Session, Depends(get_db)]


async def get_artifacts(connection: HTTPConnection) -> ArtifactStore:
    """The app's artifact store (datasets, run outputs, recordings)."""
    return connection.app.state.artifacts


ArtifactsDep = Annotated[ArtifactStore, Depends(get_artifacts)]


async def get_queue(request: Request) -> RunQueue:
    """The app's run queue (it sends runs to the workers)."""
    return request.app.state.queue


QueueDep = Annotated[RunQueue, Depends(get_queue)]


async def get_stream_slots(request: Request) -> StreamSlots:
    """The event-stream slots shared by every API process."""
    return request.app.state.stream_slots


StreamSlotsDep = Annotated[StreamSlots, Depends(get_stream_slots)]


async def get_run_feeds(request: Request) -> RunFeeds:
    """This process's shared poll loops of streamed runs."""
    return request.app.state.run_feeds


RunFeedsDep = Annotated[RunFeeds, Depends(get_run_feeds)]


async def get_login_limiter(request: Request) -> LoginLimiter:
    """The sign-in throttle shared by every API process."""
    return request.app.state.login_limiter


LoginLimiterDep = Annotated[LoginLimiter, Depends(get_login_limiter)]


async def get_series_cache(request: Request) -> SeriesCache:
    """This process's memory of finished runs' series answers."""
    return request.app.state.series


SeriesCacheDep = Annotated[SeriesCache, Depends(get_series_cache)]


SESSION_COOKIE = "pcail_session"
"""HttpOnly cookie holding the dashboard's session token."""
CSRF_COOKIE = "pcail_csrf"
"""Readable cookie holding the session's CSRF token (sent back as a header)."""
CSRF_HEADER = "x-csrf-token"
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})


def csrf_of(token: str) -> str:
    """The CSRF token bound to a session token (derived, never stored)."""
    return token_hash("csrf:" + token)[:32]


def _cookies(raw: str) -> dict[str, str]:
    jar = SimpleCookie()
    try:
        jar.load(raw)
    except CookieError:
        return {}
    return {k: m.value for k, m in jar.items()}


def token_of_headers(headers: Mapping[bytes, bytes]) -> str | None:
    """The bearer token of raw ASGI headers, else the session cookie's."""
    auth = headers.get(b"authorization", b"").decode("latin-1")
    scheme, _, value = auth.partition(" ")
    if scheme.lower() == "bearer" and value.strip():
        return value.strip()
    return _cookies(headers.get(b"cookie", b"").decode("latin-1")).get(SESSION_COOKIE)


def _unauthorized() -> HTTPException:
    return HTTPException(
        status.HTTP_401_UNAUTHORIZED,
        "missing, invalid or expired token",
        headers={"WWW-Authenticate": "Bearer"},
    )


def _user_of(session: Session, token: str | None) -> User:
    user = lookup_user(session, token)
    if user is None:
        raise _unauthorized()
    return user


def request_token(request: Request, bearer: str | None) -> str | None:
    """The request's token: the bearer header, else the session cookie.

    A write authenticated by the cookie must echo the session's CSRF token
    in ``X-CSRF-Token`` (a page of another site cannot read it).
    """
    if bearer:
        return bearer
    token = request.cookies.get(SESSION_COOKIE)
    if token and request.method not in SAFE_METHODS:
        sent = request.headers.get(CSRF_HEADER, "")
        if not hmac.compare_digest(sent, csrf_of(token)):
            raise HTTPException(
                status.HTTP_403_FORBIDDEN,
                "missing or wrong X-CSRF-Token header for a cookie-signed request",
            )
    return token


CROSS_SITE = "a sign-in from a page of another site is refused"


async def same_origin_sign_in(request: Request, settings: SettingsDep) -> None:
    """Refuse a sign-in posted by a page of another site (login CSRF).

    Browsers say where a request comes from: ``Sec-Fetch-Site`` must be
    ``same-origin`` or ``none`` (typed address) when sent, and ``Origin``,
    when sent, must be this service (its ``Host``) or one of
    ``PCAIL_CORS_ORIGINS``. Scripts send neither and are let through.

    Raises:
        HTTPException: 403 naming the rule.
    """
    site = request.headers.get("sec-fetch-site")
    origin = request.headers.get("origin")
    allowed = origin is not None and origin in settings.cors_origins
    if site is not None and site not in ("same-origin", "none") and not allowed:
        raise HTTPException(status.HTTP_403_FORBIDDEN, CROSS_SITE)
    if origin is not None and not allowed:
        host = request.headers.get("host", "")
        if origin == "null" or urlsplit(origin).netloc.lower() != host.lower():
            raise HTTPException(status.HTTP_403_FORBIDDEN, CROSS_SITE)


SameOriginSignIn = Depends(same_origin_sign_in)
"""For the sign-in routes (every other write is guarded by the CSRF token)."""


async def get_current_user(
    request: Request,
    session: SessionDep,
    token: Annotated[str | None, Depends(oauth2)],
) -> User:
    """The active user whose unexpired, unrevoked token came with the request.

    A read whose token this process checked within ``trusted_token_s`` takes
    the user from memory, on the event loop (:mod:`pcail_service.trusted_tokens`);
    every other request checks the database, in the thread pool. A user who
    still has a one-time password may only read who they are and change it.
    """
    secret = request_token(request, token)
    trusted: TrustedTokens = request.app.state.trusted_tokens
    reads = request.method in READ_ONLY_METHODS
    user = trusted.user(session, secret) if reads and secret else None
    if user is None:
        checked = await run_in_threadpool(checked_token, session, secret)
        if checked is None:
            raise _unauthorized()
        user, expires_at = checked
        if reads:
            trusted.trust(str(secret), user, expires_at)
    if user.must_change_password and request.url.path not in PASSWORD_ROUTES:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            "change your one-time password first (POST /api/v1/auth/password)",
        )
    return user


PASSWORD_ROUTES = frozenset(
    {"/api/v1/auth/me", "/api/v1/auth/password", "/api/v1/auth/session"}
)
"""Routes open to a user who must still replace a one-time password."""

CurrentUser = Annotated[User, Depends(get_current_user)]


def get_stream_caller(
    request: Request,
    settings: SettingsDep,
    token: Annotated[str | None, Depends(oauth2)],
    access_token: Annotated[
        str | None,
        Query(
            description="The bearer token, for scripts that cannot send headers "
            "(browsers use the session cookie). Never written to the access log."
        ),
    ] = None,
) -> StreamCaller:
    """The caller of an event stream, looked up in a session closed at once.

    The token may also come as ``?access_token=``; the stream keeps it to
    re-check at every poll. No database session outlives this call.
    """
    secret = request_token(request, token) or access_token
    with session_factory(settings.sqlalchemy_url)() as session:
        user = _user_of(session, secret)
        return StreamCaller(
            user_id=user.id, token=str(secret), blind=user.role == Role.labeler
        )


StreamCallerDep = Annotated[StreamCaller, Depends(get_stream_caller)]
"""Any role may read a stream; the token may come as ``?access_token=``."""

_GRANTS: dict[Role, frozenset[Role]] = {
    Role.admin: frozenset({Role.admin, Role.researcher, Role.labeler}),
    Role.researcher: frozenset({Role.researcher, Role.labeler}),
    Role.labeler: frozenset({Role.labeler}),
}
"""The roles whose permissions each role has (an admin may do everything)."""


def require(role: Role) -> Callable[[User], Awaitable[User]]:
    """A dependency that lets through only users who hold ``role``'s permissions."""

    async def check(user: CurrentUser) -> User:
        if role not in _GRANTS[Role(user.role)]:
            raise HTTPException(
                status.HTTP_403_FORBIDDEN, f"this needs the {role.value} role"
            )
        return user

    return check


Labeler = Annotated[User, Depends(require(Role.labeler))]
Researcher = Annotated[User, Depends(require(Role.researcher))]
Admin = Annotated[User, Depends(require(Role.admin))]

Offset = Annotated[int, Query(ge=0, le=2**31 - 1, description="Rows to skip.")]
Limit = Annotated[int, Query(ge=1, le=500, description="Rows to return.")]

MAX_ID = 2**31 - 1
"""Largest row id (PostgreSQL's integer); larger path ids are a 422, not a 500."""
Id = Annotated[int, Path(ge=-MAX_ID, le=MAX_ID, description="A row id.")]
"""A row id in a path."""


def check_owner(user: User, owner_id: int | None, what: str) -> None:
    """Refuse a change to ``what`` unless ``user`` made it or is an admin.

    Raises:
        HTTPException: 403 naming the rule.
    """
    if user.role != Role.admin and owner_id != user.id:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            f"{what} belongs to another user; only its owner or an admin may change it",
        )


QueryId = Annotated[int | None, Query(ge=-MAX_ID, le=MAX_ID)]
"""An optional row id in a query string."""


def run_or_404(session: Session, run_id: int, *, tags: bool = True) -> Run:
    """Run ``run_id`` with its tags in the same query (a join, not a second
    select); ``tags=False`` leaves them unread until used.

    Raises:
        HTTPException: 404 when there is none.
    """
    options = (joinedload(Run.tags),) if tags else (lazyload(Run.tags),)
    run = session.get(Run, run_id, options=options)
    if run is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"There is no run {run_id}.")
    return run


def get_path_run(run_id: Id, session: SessionDep) -> Run:
    """The run of the path (404 if there is none).

    A route declares it after its caller, so a stranger gets 401, not 404;
    a route that also validates a body or query parameters calls
    :func:`run_or_404` instead, so that a bad request is a 422 whether or not
    the run exists.
    """
    return run_or_404(session, run_id)


RunDep = Annotated[Run, Depends(get_path_run)]


def check_run_exists(session: Session, run_id: int) -> None:
    """404 unless run ``run_id`` exists: one indexed lookup, no run row loaded,
    for routes that read only rows that point at the run. Called in the
    route's body (after its caller is checked), which is one thread-pool
    hop fewer than a dependency.

    Raises:
        HTTPException: 404 when there is none.
    """
    if session.scalar(select(Run.id).where(Run.id == run_id)) is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"There is no run {run_id}.")


async def get_owned_run(user: Researcher, run: RunDep) -> Run:
    """The run of the path, if the caller launched it or is an admin (403 else)."""
    check_owner(user, run.created_by_id, f"run {run.id}")
    return run


OwnedRunDep = Annotated[Run, Depends(get_owned_run)]
"""A run its caller may change: cancel, retry, delete."""


def rollout_or_404(session: Session, run_id: int, rollout_id: int) -> Rollout:
    """Rollout ``rollout_id`` of run ``run_id``.

    Raises:
        HTTPException: 404 when the run has no such rollout.
    """
    rollout = crud.run_rollout(session, run_id, rollout_id)
    if rollout is None:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"run {run_id} has no rollout {rollout_id}"
        )
    return rollout


def get_path_rollout(run_id: Id, rollout_id: Id, session: SessionDep) -> Rollout:
    """The rollout of the path (404 unless it is one of the path's run's)."""
    return rollout_or_404(session, run_id, rollout_id)


RolloutDep = Annotated[Rollout, Depends(get_path_rollout)]
