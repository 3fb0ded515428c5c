"""FastAPI dependencies: settings, a database session, the caller and their role."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from datetime import UTC, datetime
from typing import Annotated

from fastapi import Depends, HTTPException, Query, Request, status
from fastapi.security import OAuth2PasswordBearer
from sqlalchemy import select
from sqlalchemy.orm import Session

from backend.db import session_factory
from backend.models import ApiToken, Role, User
from backend.security import token_hash
from backend.settings import Settings

oauth2 = OAuth2PasswordBearer(tokenUrl="/api/v1/auth/login", auto_error=False)


def get_settings_dep(request: Request) -> Settings:
    """The settings the app was made with."""
    return request.app.state.settings


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]


def get_db(settings: SettingsDep) -> Iterator[Session]:
    """A session for one request; the route commits what it changes."""
    with session_factory(settings.sqlalchemy_url)() as session:
        yield session


SessionDep = Annotated[Session, Depends(get_db)]


def get_current_user(
    session: SessionDep, token: Annotated[str | None, Depends(oauth2)]
) -> User:
    """The active user whose unexpired, unrevoked token came with the request."""
    return _user_of(session, token)


def _user_of(session: Session, token: str | None) -> User:
    unauthorized = HTTPException(
        status.HTTP_401_UNAUTHORIZED,
        "missing, invalid or expired token",
        headers={"WWW-Authenticate": "Bearer"},
    )
    if not token:
        raise unauthorized
    row = session.scalar(
        select(ApiToken).where(ApiToken.token_hash == token_hash(token))
    )
    if (
        row is None
        or row.revoked_at is not None
        or row.expires_at <= datetime.now(UTC)
        or not row.user.is_active
    ):
        raise unauthorized
    return row.user


CurrentUser = Annotated[User, Depends(get_current_user)]


def get_stream_user(
    session: SessionDep,
    token: Annotated[str | None, Depends(oauth2)],
    access_token: Annotated[
        str | None,
        Query(
            description="The bearer token, for clients that cannot send headers "
            "(a browser's EventSource)."
        ),
    ] = None,
) -> User:
    """Like :func:`get_current_user`, also taking the token from the query."""
    return _user_of(session, token or access_token)


StreamUser = Annotated[User, Depends(get_stream_user)]
"""Any role may read a stream; the token may come as ``?access_token=``."""

_GRANTS: dict[Role, frozenset[Role]] = {
    Role.admin: frozenset({Role.admin, Role.researcher, Role.labeler}),
    Role.researcher: frozenset({Role.researcher, Role.labeler}),
    Role.labeler: frozenset({Role.labeler}),
}
"""The roles whose permissions each role has (an admin may do everything)."""


def require(role: Role) -> Callable[[User], User]:
    """A dependency that lets through only users who hold ``role``'s permissions."""

    def check(user: CurrentUser) -> User:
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
