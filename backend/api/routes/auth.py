"""Login, the caller's identity, and API tokens for scripts."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from typing import Annotated

from fastapi import APIRouter, Depends, HTTPException, status
from fastapi.security import OAuth2PasswordRequestForm
from sqlalchemy import select

from backend.deps import CurrentUser, SessionDep, SettingsDep
from backend.models import ApiToken, User
from backend.schemas.auth import (
    ApiTokenCreate,
    ApiTokenPublic,
    ApiTokenSecret,
    LoginToken,
    UserPublic,
)
from backend.security import new_token, token_hash, verify_password

router = APIRouter(prefix="/auth", tags=["auth"])


def _issue(session: SessionDep, user: User, name: str, expires: datetime) -> tuple:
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


@router.post("/login", response_model=LoginToken)
def login(
    session: SessionDep,
    settings: SettingsDep,
    form: Annotated[OAuth2PasswordRequestForm, Depends()],
) -> LoginToken:
    """Exchange email (``username``) and password for a bearer token."""
    user = session.scalar(select(User).where(User.email == form.username))
    if user is None or not verify_password(form.password, user.password_hash):
        raise HTTPException(status.HTTP_401_UNAUTHORIZED, "wrong email or password")
    if not user.is_active:
        raise HTTPException(status.HTTP_403_FORBIDDEN, "this user is deactivated")
    expires = datetime.now(UTC) + timedelta(hours=settings.session_token_hours)
    _, secret = _issue(session, user, "login", expires)
    return LoginToken(access_token=secret, expires_at=expires)


@router.get("/me", response_model=UserPublic)
def me(user: CurrentUser) -> User:
    """The user the token belongs to."""
    return user


@router.post(
    "/tokens", response_model=ApiTokenSecret, status_code=status.HTTP_201_CREATED
)
def create_token(
    body: ApiTokenCreate, session: SessionDep, settings: SettingsDep, user: CurrentUser
) -> ApiTokenSecret:
    """Make a named API token; its secret is shown only in this answer."""
    if body.expires_in_days > settings.api_token_days_max:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"expires_in_days: at most {settings.api_token_days_max}",
        )
    expires = datetime.now(UTC) + timedelta(days=body.expires_in_days)
    row, secret = _issue(session, user, body.name, expires)
    return ApiTokenSecret(
        **ApiTokenPublic.model_validate(row).model_dump(), token=secret
    )


@router.get("/tokens", response_model=list[ApiTokenPublic])
def list_tokens(session: SessionDep, user: CurrentUser) -> list[ApiToken]:
    """The caller's tokens, newest first."""
    stmt = (
        select(ApiToken).where(ApiToken.user_id == user.id).order_by(ApiToken.id.desc())
    )
    return list(session.scalars(stmt))


@router.delete("/tokens/{token_id}", status_code=status.HTTP_204_NO_CONTENT)
def revoke_token(token_id: int, session: SessionDep, user: CurrentUser) -> None:
    """Revoke one of the caller's tokens."""
    row = session.get(ApiToken, token_id)
    if row is None or row.user_id != user.id:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no token {token_id}")
    if row.revoked_at is None:
        row.revoked_at = datetime.now(UTC)
        session.commit()
