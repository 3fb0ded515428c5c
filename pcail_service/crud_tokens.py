"""Data access for API tokens: the queries sign-in, sign-out and token routes run.

Like ``pcail_service.crud``, each function takes the request's session and
returns rows or values, never an HTTP answer; writes are not committed.
"""

from __future__ import annotations

from collections.abc import Collection
from datetime import UTC, datetime

from sqlalchemy import func, select, update
from sqlalchemy.orm import Session

from pcail_service.models import ApiToken
from pcail_service.security import token_hash


def revoke_all(session: Session, user_id: int, keep: int | None = None) -> None:
    """Revoke every live token of a user but ``keep`` (not committed)."""
    where = [ApiToken.user_id == user_id, ApiToken.revoked_at.is_(None)]
    if keep is not None:
        where.append(ApiToken.id != keep)
    session.execute(update(ApiToken).where(*where).values(revoked_at=datetime.now(UTC)))


def revoke_secret(session: Session, secret: str) -> None:
    """Revoke the token whose secret is ``secret`` if it is live (not committed)."""
    session.execute(
        update(ApiToken)
        .where(ApiToken.token_hash == token_hash(secret), ApiToken.revoked_at.is_(None))
        .values(revoked_at=datetime.now(UTC))
    )


def token_id(session: Session, secret: str) -> int | None:
    """The id of the token whose secret is ``secret``, or None."""
    stmt = select(ApiToken.id).where(ApiToken.token_hash == token_hash(secret))
    return session.scalar(stmt)


def token_expiry(session: Session, secret: str) -> datetime | None:
    """When the token whose secret is ``secret`` expires (as stored), or None."""
    stmt = select(ApiToken.expires_at).where(ApiToken.token_hash == token_hash(secret))
    return session.scalar(stmt)


def live_tokens(session: Session, user_id: int, but_names: Collection[str]) -> int:
    """How many unrevoked, unexpired tokens of a user are not named in
    ``but_names``."""
    live = session.scalar(
        select(func.count())
        .select_from(ApiToken)
        .where(
            ApiToken.user_id == user_id,
            ApiToken.revoked_at.is_(None),
            ApiToken.expires_at > datetime.now(UTC),
            ApiToken.name.not_in(tuple(but_names)),
        )
    )
    return live or 0


def user_tokens(session: Session, user_id: int) -> list[ApiToken]:
    """Every token of a user, newest first."""
    stmt = (
        select(ApiToken).where(ApiToken.user_id == user_id).order_by(ApiToken.id.desc())
    )
    return list(session.scalars(stmt))
