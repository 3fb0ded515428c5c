"""Marking runs whose worker stopped heartbeating ``lost``."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from pcail_service.models import Run, RunStatus


def reap(session: Session, timeout_s: float, now: datetime | None = None) -> list[int]:
    """Mark running runs with a heartbeat older than ``timeout_s`` lost.

    Returns:
        The ids of the runs marked, committed.
    """
    now = now or datetime.now(UTC)
    cutoff = now - timedelta(seconds=timeout_s)
    stale = Run.status == RunStatus.running.value, Run.heartbeat_at < cutoff
    ids = list(session.scalars(select(Run.id).where(*stale)))
    if ids:
        session.execute(
            update(Run)
            .where(Run.id.in_(ids), *stale)
            .values(
                status=RunStatus.lost.value,
                finished_at=now,
                error=f"no heartbeat for {timeout_s:g} s: the worker died",
            )
        )
        session.commit()
    return ids
