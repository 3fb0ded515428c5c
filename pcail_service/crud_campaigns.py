"""Data access for labeling campaigns: the queries the campaign routes run.

Like ``pcail_service.crud``, each function takes the request's session and
returns rows or values, never an HTTP answer. A campaign's items and answers
are read by ``pcail_service.campaigns``.
"""

from __future__ import annotations

from collections.abc import Collection

from sqlalchemy import select
from sqlalchemy.orm import Session

from pcail_service.models import Campaign, CampaignAnswer, CampaignItem, Role, User

CAMPAIGNS_LISTED = 500
"""The most campaigns one listing returns."""


def is_assigned(session: Session, campaign_id: int, user_id: int) -> bool:
    """Whether the user has an item (answered or not) in the campaign."""
    mine = session.scalar(
        select(CampaignAnswer.id)
        .join(CampaignItem, CampaignAnswer.item_id == CampaignItem.id)
        .where(
            CampaignItem.campaign_id == campaign_id, CampaignAnswer.user_id == user_id
        )
        .limit(1)
    )
    return mine is not None


def campaign_named(session: Session, dataset_id: int, name: str) -> int | None:
    """The id of the dataset's campaign called ``name``, or None."""
    return session.scalar(
        select(Campaign.id).where(
            Campaign.dataset_id == dataset_id, Campaign.name == name
        )
    )


def campaigns(
    session: Session, dataset_id: int | None, assigned_to: int | None
) -> list[Campaign]:
    """Campaigns newest first (of one dataset when ``dataset_id``; only those
    with an item of user ``assigned_to`` when given), at most
    ``CAMPAIGNS_LISTED``."""
    stmt = select(Campaign).order_by(Campaign.id.desc())
    if dataset_id is not None:
        stmt = stmt.where(Campaign.dataset_id == dataset_id)
    if assigned_to is not None:
        stmt = stmt.where(
            Campaign.id.in_(
                select(CampaignItem.campaign_id)
                .join(CampaignAnswer, CampaignAnswer.item_id == CampaignItem.id)
                .where(CampaignAnswer.user_id == assigned_to)
            )
        )
    return list(session.scalars(stmt.limit(CAMPAIGNS_LISTED)))


def assignable_users(session: Session) -> list[User]:
    """Active labelers and researchers, by email."""
    stmt = (
        select(User)
        .where(User.is_active.is_(True), User.role.in_([Role.labeler, Role.researcher]))
        .order_by(User.email)
    )
    return list(session.scalars(stmt))


def users_with_ids(session: Session, ids: Collection[int]) -> dict[int, User]:
    """The users of ``ids`` that exist, by id."""
    return {u.id: u for u in session.scalars(select(User).where(User.id.in_(ids)))}


def user_ids_by_email(session: Session, emails: Collection[str]) -> dict[str, int]:
    """The ids of the users whose email is one of ``emails``, by email."""
    rows = session.scalars(select(User).where(User.email.in_(emails)))
    return {u.email: u.id for u in rows}
