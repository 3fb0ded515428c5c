"""Slots that every API process sees: at most ``limit`` live leases per owner.

A lease is a row of ``leases`` held until ``expires_at`` unless renewed, so
the slots of a process that died free themselves after ``ttl_s``. Taking
one inserts the row first and counts second (each in its own transaction):
two processes racing for the last slot may both be refused, never both
admitted, so the limit holds across processes on SQLite and PostgreSQL.
"""

from __future__ import annotations

import time

from sqlalchemy import delete, func, select, update

from pcail_service.db import session_factory
from pcail_service.models import Lease


class Leases:
    """The leases of one kind (``stream``, ``login``...)."""

    def __init__(self, url: str, kind: str, limit: int, ttl_s: float) -> None:
        self.factory = session_factory(url)
        self.kind = kind
        self.limit = limit
        self.ttl_s = ttl_s

    def take(self, owner: str) -> int | None:
        """A new lease of ``owner``'s, or None when it holds ``limit`` already."""
        now = time.time()
        with self.factory() as session, session.begin():
            session.execute(
                delete(Lease).where(
                    Lease.kind == self.kind,
                    Lease.owner == owner,
                    Lease.expires_at <= now,
                )
            )
            lease = Lease(kind=self.kind, owner=owner, expires_at=now + self.ttl_s)
            session.add(lease)
        with self.factory() as session, session.begin():
            held = self.held(owner, session)
            if held > self.limit:
                session.execute(delete(Lease).where(Lease.id == lease.id))
                return None
        return lease.id

    def held(self, owner: str, session=None) -> int:
        """Live leases of ``owner``."""
        stmt = select(func.count()).where(
            Lease.kind == self.kind,
            Lease.owner == owner,
            Lease.expires_at > time.time(),
        )
        if session is not None:
            return session.scalar(stmt) or 0
        with self.factory() as own:
            return own.scalar(stmt) or 0

    def renew(self, lease_ids: list[int]) -> None:
        """Push the leases' expiry ``ttl_s`` ahead."""
        if lease_ids:
            with self.factory() as session, session.begin():
                session.execute(
                    update(Lease)
                    .where(Lease.id.in_(lease_ids))
                    .values(expires_at=time.time() + self.ttl_s)
                )

    def give_back(self, lease_id: int) -> None:
        """End a lease."""
        with self.factory() as session, session.begin():
            session.execute(delete(Lease).where(Lease.id == lease_id))
