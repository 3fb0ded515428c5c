"""First start: the first admin, and the bundled datasets registered."""

from __future__ import annotations

import logging
from pathlib import Path

from sqlalchemy import select
from sqlalchemy.orm import Session

from pcail.data import DatasetError
from pcail_service import datasets
from pcail_service.models import Dataset, Role, User
from pcail_service.security import hash_password, one_time_password
from pcail_service.settings import Settings

log = logging.getLogger(__name__)


def ensure_admin(session: Session, settings: Settings) -> str | None:
    """Create the first admin when there is none.

    The password is ``PCAIL_ADMIN_PASSWORD``; without it a one-time password
    is generated and returned (the caller prints it once), and the admin must
    replace it before doing anything else. Never a default.

    Returns:
        The generated password, or None when none was generated.
    """
    if session.scalar(select(User.id).where(User.role == Role.admin.value)):
        return None
    given = settings.admin_password.get_secret_value()
    password = given or one_time_password()
    session.add(
        User(
            email=settings.admin_email.lower(),
            full_name="Administrator",
            role=Role.admin.value,
            password_hash=hash_password(password),
            must_change_password=not given,
        )
    )
    session.commit()
    return None if given else password


def bundled_dir(settings: Settings) -> Path:
    """Where the datasets registered at start-up live."""
    if settings.bundled_datasets_dir is not None:
        return settings.bundled_datasets_dir
    import pcail.data

    return Path(pcail.data.__file__).parent / "bundled"


def register_bundled(session: Session, settings: Settings) -> list[str]:
    """Register every ``*.npz`` of the bundled folder not registered yet.

    Returns:
        The names registered now.
    """
    folder = bundled_dir(settings)
    added = []
    for path in sorted(folder.glob("*.npz")) if folder.is_dir() else []:
        name = f"bundled/{path.stem}"
        if session.scalar(select(Dataset.id).where(Dataset.name == name)):
            continue
        try:
            datasets.register(
                session, name=name, path=path, env_id=None, source="bundled"
            )
        except DatasetError as exc:
            log.warning("skipping bundled dataset %s: %s", path, exc)
            session.rollback()
            continue
        session.commit()
        added.append(name)
    return added
