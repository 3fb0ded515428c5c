"""Who may open an event stream, and how many each user has open.

A stream authenticates in a short session of its own (it never keeps a
request's database session, so no pooled connection is held between its
polls), counts against its user's :class:`StreamSlots` (429 over
``PCAIL_SSE_STREAMS_PER_USER``, in every API process together) and has its
token re-checked at every poll (pcail_service.run_feed), so it ends when the token
is revoked, its user signs out or is deactivated.
"""

from __future__ import annotations

from dataclasses import dataclass

from fastapi import HTTPException, status

from pcail_service.leases import Leases


@dataclass(frozen=True)
class StreamCaller:
    """The user of a stream, the token that opened it, whether they label blind."""

    user_id: int
    token: str
    blind: bool


class StreamSlots:
    """Open streams per user, at most ``per_user`` each, across every API process.

    Each open stream holds a lease (pcail_service.leases) that its poll loop renews;
    a process that dies frees its streams' slots after ``ttl_s``.
    """

    def __init__(self, url: str, per_user: int, ttl_s: float = 60.0) -> None:
        self.per_user = per_user
        self.leases = Leases(url, "stream", per_user, ttl_s)

    def take(self, user_id: int) -> int:
        """One of the user's slots (a lease id; blocking, run it in a thread).

        Raises:
            HTTPException: 429 when the user has ``per_user`` streams open.
        """
        lease = self.leases.take(str(user_id))
        if lease is None:
            raise HTTPException(
                status.HTTP_429_TOO_MANY_REQUESTS,
                f"you have {self.per_user} event streams open, the most "
                "allowed; close one first",
                headers={"Retry-After": "5"},
            )
        return lease

    def renew(self, lease_ids: list[int]) -> None:
        """Keep these slots held for another ``ttl_s``."""
        self.leases.renew(lease_ids)

    def give_back(self, lease_id: int) -> None:
        """Free a slot."""
        self.leases.give_back(lease_id)
