"""Login (bearer token or browser session cookie), password changes, API tokens."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from typing import Annotated, Any

from fastapi import APIRouter, Depends, HTTPException, Request, Response, status
from fastapi.concurrency import run_in_threadpool
from fastapi.security import OAuth2PasswordRequestForm
from sqlalchemy.orm import Session

from pcail_service import crud, crud_tokens, passwords
from pcail_service.deps import (
    CSRF_COOKIE,
    SESSION_COOKIE,
    CurrentUser,
    Id,
    LoginLimiterDep,
    SameOriginSignIn,
    SessionDep,
    SettingsDep,
    csrf_of,
    token_of_headers,
)
from pcail_service.models import ApiToken, User
from pcail_service.ratelimit import LoginLimiter
from pcail_service.schemas.auth import (
    SESSION_TOKEN_NAMES,
    ApiTokenCreate,
    ApiTokenPublic,
    ApiTokenSecret,
    LoginToken,
    PasswordChange,
    SessionPublic,
    UserPublic,
)
from pcail_service.security import new_token, token_hash
from pcail_service.settings import Settings

router = APIRouter(prefix="/auth", tags=["auth"])
LoginForm = Annotated[OAuth2PasswordRequestForm, Depends()]
WRONG = "wrong email or password"


def _issue(session: Session, user: User, name: str, expires: datetime) -> tuple:
    secret = new_token()
    row = ApiToken(
        user_id=user.id,
        name=name,
        token_hash=token_hash(secret),
        prefix=secret[:12],
        expires_at=expires,
    )
    session.add(row)
    session.commit()
    return row, secret


def _too_many(wait: int) -> HTTPException:
    return HTTPException(
        status.HTTP_429_TOO_MANY_REQUESTS,
        f"too many login attempts; try again in {wait} s",
        headers={"Retry-After": str(max(1, wait))},
    )


async def _authenticate(
    request: Request, session: Session, form: LoginForm, limiter: LoginLimiter
) -> User:
    """The user of a correct email and password, throttled (429) and timed alike.

    A wrong password, an unknown email and a deactivated account all answer
    the same 401 after the same argon2 work.
    """
    email = form.username.strip().lower()[:255]
    client = request.client.host if request.client else "?"
    wait = limiter.retry_after(email, client)
    if wait:
        raise _too_many(wait)
    if not limiter.enter(client):
        raise _too_many(1)
    try:
        user = None
        if "\x00" not in email:  # PostgreSQL refuses NUL; no email has one
            user = await run_in_threadpool(crud.user_with_email, session, email)
        ok = await passwords.verify(
            form.password[: passwords.MAX_LENGTH], user.password_hash if user else None
        )
    finally:
        limiter.leave(client)
    if user is None or not ok or not user.is_active:
        limiter.failed(email, client)
        raise HTTPException(
            status.HTTP_401_UNAUTHORIZED, WRONG, headers={"WWW-Authenticate": "Bearer"}
        )
    limiter.succeeded(email)
    return user


def _session_expiry(settings: Settings) -> datetime:
    return datetime.now(UTC) + timedelta(hours=settings.session_token_hours)


async def _sign_in(
    request: Request,
    session: Session,
    settings: Settings,
    form: LoginForm,
    limiter: LoginLimiter,
    name: str,
) -> tuple[User, str, datetime]:
    """The user, a new session token named ``name`` and when it expires."""
    user = await _authenticate(request, session, form, limiter)
    expires = _session_expiry(settings)
    _, secret = await run_in_threadpool(_issue, session, user, name, expires)
    return user, secret, expires


_SIGN_IN: dict[str, Any] = {
    "dependencies": [SameOriginSignIn],
    "responses": {
        403: {"description": "Posted by a page of another site (login CSRF)."},
        429: {"description": "Too many attempts; see Retry-After."},
    },
}
"""What both sign-in routes declare: the origin check and their refusals."""


@router.post(
    "/login",
    **_SIGN_IN,
    response_model=LoginToken,
)
async def login(
    request: Request,
    session: SessionDep,
    settings: SettingsDep,
    form: LoginForm,
    limiter: LoginLimiterDep,
) -> LoginToken:
    """Exchange email (``username``) and password for a bearer token.

    Emails are compared case-insensitively. Repeated failures of an account
    or an address are answered 429 with ``Retry-After``.
    """
    user, secret, expires = await _sign_in(
        request, session, settings, form, limiter, "login"
    )
    return LoginToken(
        access_token=secret,
        expires_at=expires,
        must_change_password=user.must_change_password,
    )


def set_session_cookies(
    response: Response, request: Request, secret: str, expires: datetime
) -> str:
    """Put a session token in an HttpOnly cookie and its CSRF token beside it."""
    secure = request.url.scheme == "https"
    max_age = int((expires - datetime.now(UTC)).total_seconds())
    csrf = csrf_of(secret)
    response.set_cookie(
        SESSION_COOKIE,
        secret,
        max_age=max_age,
        path="/",
        httponly=True,
        samesite="strict",
        secure=secure,
    )
    response.set_cookie(
        CSRF_COOKIE, csrf, max_age=max_age, path="/", samesite="strict", secure=secure
    )
    return csrf


@router.post(
    "/session",
    **_SIGN_IN,
    response_model=SessionPublic,
)
async def open_session(
    request: Request,
    response: Response,
    session: SessionDep,
    settings: SettingsDep,
    form: LoginForm,
    limiter: LoginLimiterDep,
) -> SessionPublic:
    """Sign a browser in: the token goes to an HttpOnly, SameSite cookie.

    The session lasts ``PCAIL_SESSION_TOKEN_HOURS`` in every tab. Writes
    signed by the cookie must send the ``pcail_csrf`` cookie's value as the
    ``X-CSRF-Token`` header.
    """
    user, secret, expires = await _sign_in(
        request, session, settings, form, limiter, "browser"
    )
    csrf = set_session_cookies(response, request, secret, expires)
    return SessionPublic(
        user=UserPublic.model_validate(user), expires_at=expires, csrf_token=csrf
    )


@router.delete("/session", status_code=status.HTTP_204_NO_CONTENT)
def close_session(request: Request, session: SessionDep) -> Response:
    """Sign the browser out: its session token is revoked, its cookies cleared."""
    token = request.cookies.get(SESSION_COOKIE)
    if token:
        crud_tokens.revoke_secret(session, token)
        session.commit()
    response = Response(status_code=status.HTTP_204_NO_CONTENT)
    response.delete_cookie(SESSION_COOKIE, path="/")
    response.delete_cookie(CSRF_COOKIE, path="/")
    return response


@router.get("/me", response_model=UserPublic)
def me(user: CurrentUser) -> User:
    """The user the token belongs to."""
    return user


@router.post("/password", status_code=status.HTTP_204_NO_CONTENT)
async def change_password(
    body: PasswordChange,
    request: Request,
    session: SessionDep,
    settings: SettingsDep,
    user: CurrentUser,
) -> Response:
    """Replace the caller's password; every other token of theirs is revoked.

    A browser session is renewed (new cookies); a bearer caller keeps using
    the token it sent.
    """
    if not await passwords.verify(body.current_password, user.password_hash):
        raise HTTPException(
            status.HTTP_403_FORBIDDEN, "current_password: that is not your password"
        )
    if body.new_password == body.current_password:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            "new_password: must differ from the current one",
        )
    try:
        passwords.check(body.new_password, user.email)
    except passwords.WeakPassword as exc:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT, f"new_password: {exc}"
        ) from exc
    new_hash = await passwords.hash_(body.new_password)
    response = Response(status_code=status.HTTP_204_NO_CONTENT)

    def store() -> None:
        user.password_hash = new_hash
        user.must_change_password = False
        bearer = request.headers.get("authorization", "").partition(" ")[2].strip()
        keep = None
        if bearer:
            keep = crud_tokens.token_id(session, bearer)
        crud_tokens.revoke_all(session, user.id, keep)
        session.commit()
        if not bearer and request.cookies.get(SESSION_COOKIE):
            expires = _session_expiry(settings)
            _, secret = _issue(session, user, "browser", expires)
            set_session_cookies(response, request, secret, expires)

    await run_in_threadpool(store)
    return response


def _maker_expiry(session: Session, request: Request) -> datetime | None:
    """When the token that signed ``request`` expires (None: not found)."""
    token = token_of_headers(dict(request.scope.get("headers", [])))
    if token is None:
        return None
    expires = crud_tokens.token_expiry(session, token)
    if expires is not None and expires.tzinfo is None:
        expires = expires.replace(tzinfo=UTC)  # SQLite keeps no zone
    return expires


async def _may_outlive_maker(
    request: Request,
    settings: Settings,
    limiter: LoginLimiter,
    user: User,
    password: str | None,
) -> bool:
    """Whether the new token may outlive its maker: the operator allows it, or
    the caller typed their password (throttled like a sign-in; 403 if wrong)."""
    if settings.api_tokens_outlive_creator:
        return True
    if password is None:
        return False
    client = request.client.host if request.client else "?"
    wait = limiter.retry_after(user.email, client)
    if wait:
        raise _too_many(wait)
    if not await passwords.verify(password, user.password_hash):
        limiter.failed(user.email, client)
        raise HTTPException(
            status.HTTP_403_FORBIDDEN, "current_password: that is not your password"
        )
    return True


@router.post(
    "/tokens",
    response_model=ApiTokenSecret,
    status_code=status.HTTP_201_CREATED,
    responses={
        403: {"description": "current_password is wrong."},
        409: {"description": "The caller holds PCAIL_API_TOKENS_MAX live tokens."},
    },
)
async def create_token(
    body: ApiTokenCreate,
    request: Request,
    session: SessionDep,
    settings: SettingsDep,
    limiter: LoginLimiterDep,
    user: CurrentUser,
) -> ApiTokenSecret:
    """Make a named API token; its secret is shown only in this answer.

    Every live token the caller made counts against ``PCAIL_API_TOKENS_MAX``
    (the names ``login`` and ``browser`` belong to sign-ins). The token may
    not outlive the one that makes it (422) unless ``current_password`` is
    sent or ``PCAIL_API_TOKENS_OUTLIVE_CREATOR`` is set.
    """
    if body.expires_in_days > settings.api_token_days_max:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"expires_in_days: at most {settings.api_token_days_max}",
        )
    expires = datetime.now(UTC) + timedelta(days=body.expires_in_days)
    maker_ends = await run_in_threadpool(_maker_expiry, session, request)
    longer = maker_ends is None or expires > maker_ends
    if longer and not await _may_outlive_maker(
        request, settings, limiter, user, body.current_password
    ):
        ends = f"{maker_ends:%Y-%m-%d %H:%M} UTC" if maker_ends else "unknown"
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"expires_in_days: the token would outlive the one making it (which "
            f"ends {ends}); send current_password to make a longer one",
        )

    def issue() -> tuple:
        live = crud_tokens.live_tokens(session, user.id, SESSION_TOKEN_NAMES)
        if live >= settings.api_tokens_max:
            raise HTTPException(
                status.HTTP_409_CONFLICT,
                f"you have {live} live API tokens, the most allowed; revoke one first",
            )
        return _issue(session, user, body.name, expires)

    row, secret = await run_in_threadpool(issue)
    return ApiTokenSecret(
        **ApiTokenPublic.model_validate(row).model_dump(), token=secret
    )


@router.get("/tokens", response_model=list[ApiTokenPublic])
def list_tokens(session: SessionDep, user: CurrentUser) -> list[ApiToken]:
    """The caller's tokens (sessions included), newest first."""
    return crud_tokens.user_tokens(session, user.id)


@router.delete("/tokens/{token_id}", status_code=status.HTTP_204_NO_CONTENT)
def revoke_token(token_id: Id, session: SessionDep, user: CurrentUser) -> None:
    """Revoke one of the caller's tokens."""
    row = session.get(ApiToken, token_id)
    if row is None or row.user_id != user.id:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no token {token_id}")
    if row.revoked_at is None:
        row.revoked_at = datetime.now(UTC)
        session.commit()
