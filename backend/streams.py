"""Who may open an event stream, and how many each user has open.

A stream authenticates in a short session of its own (it never keeps a
request's database session, so no pooled connection is held between its
polls), counts against its user's :class:`StreamSlots` (429 over
``PCAIL_SSE_STREAMS_PER_USER``) and re-checks its token at every poll, so it
ends when the token is revoked, its user signs out or is deactivated.
"""

from __future__ import annotations

import contextlib
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass

from fastapi import HTTPException, status


@dataclass(frozen=True)
class StreamCaller:
    """The user of a stream, the token that opened it, whether they label blind."""

    user_id: int
    token: str
    blind: bool


class StreamSlots:
    """Open streams per user, at most ``per_user`` each (event-loop only)."""

    def __init__(self, per_user: int) -> None:
        self.per_user = per_user
        self.open: Counter[int] = Counter()

    @contextlib.contextmanager
    def hold(self, user_id: int) -> Iterator[None]:
        """Take one of the user's slots for the ``with`` block.

        Raises:
            HTTPException: 429 when the user has ``per_user`` streams open.
        """
        if self.open[user_id] >= self.per_user:
            raise HTTPException(
                status.HTTP_429_TOO_MANY_REQUESTS,
                f"you have {self.open[user_id]} event streams open, the most "
                "allowed; close one first",
                headers={"Retry-After": "5"},
            )
        self.open[user_id] += 1
        try:
            yield
        finally:
            self.open[user_id] -= 1
            if not self.open[user_id]:
                del self.open[user_id]
