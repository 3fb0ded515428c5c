"""What an API process remembers of the tokens it has checked, for reads.

Checking a token is a query (the token row with its user): a fifth of the
CPU of a small GET. A GET or HEAD whose token this process checked less
than ``ttl_s`` seconds ago takes the user from memory instead and does the
rest of the check here (the token's own expiry, compared with the clock).
The price: a token revoked, or a user deactivated or demoted, by another
API process or directly in the database, is still honoured by this process's
reads for at most ``ttl_s`` seconds. Writes always check the database, and a
write answered by this process forgets every token it trusted, so a
sign-out or a revocation made through this process holds here at once.

The user comes back as a copy placed in the caller's session without a query
(``Session.merge(load=False)``, SQLAlchemy's pattern for cached objects), so
routes get an ordinary persistent ``User``.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from datetime import UTC, datetime

from sqlalchemy import inspect
from sqlalchemy.orm import Session, make_transient_to_detached

from pcail_service.models import User
from pcail_service.security import token_hash


class TrustedTokens:
    """Users of recently checked tokens, by token hash; safe across threads.

    Args:
        ttl_s: How long a check is trusted (0: never; every read queries).
        max_entries: Oldest-checked entries are dropped beyond this many.
    """

    def __init__(self, ttl_s: float, max_entries: int = 10_000) -> None:
        self.ttl_s = ttl_s
        self.max_entries = max_entries
        self._entries: OrderedDict[str, tuple[float, datetime, User]] = OrderedDict()
        self._lock = threading.Lock()

    def user(self, session: Session, token: str) -> User | None:
        """The token's user, placed in ``session``, if this process checked the
        token less than ``ttl_s`` ago and it has not expired since; else None
        (the caller checks it in the database and calls :meth:`trust`)."""
        if self.ttl_s <= 0:
            return None
        key = token_hash(token)
        with self._lock:
            entry = self._entries.get(key)
        if entry is None:
            return None
        checked, expires_at, snapshot = entry
        if time.monotonic() - checked >= self.ttl_s or expires_at <= datetime.now(UTC):
            with self._lock:
                self._entries.pop(key, None)
            return None
        return session.merge(snapshot, load=False)

    def trust(self, token: str, user: User, expires_at: datetime) -> None:
        """Remember that ``token`` (expiring at ``expires_at``) is ``user``'s."""
        if self.ttl_s <= 0:
            return
        key, entry = token_hash(token), (time.monotonic(), expires_at, _snapshot(user))
        with self._lock:
            self._entries[key] = entry
            self._entries.move_to_end(key)
            while len(self._entries) > self.max_entries:
                self._entries.popitem(last=False)

    def forget_all(self) -> None:
        """Trust no token until it is checked again (after any write)."""
        with self._lock:
            self._entries.clear()


def _snapshot(user: User) -> User:
    """A detached copy of ``user``'s columns, tied to no session, so that a
    commit or close of the session that loaded it leaves the copy as read."""
    columns = {a.key: getattr(user, a.key) for a in inspect(User).column_attrs}
    copy = User(**columns)
    make_transient_to_detached(copy)
    return copy
