"""Login throttling: per account and per client address, with back-off.

Each key (an email, a client address) may fail ``free`` times within
``window_s``; every failure after that locks the key for ``base_s`` seconds
from that failure, doubled per further failure up to ``window_s``:
``lock = min(window_s, base_s * 2 ** (n - free - 1))`` for ``n`` failures in
the window. A success clears the account's count (not the address's). At
most ``in_flight`` logins of one address are checked at a time; more are
refused at once. Locked and refused attempts are answered 429 with
``Retry-After`` and never reach the password hash.

State is in the database (``login_failures``, one row per failure under a
SHA-256 of its key, rows older than the window deleted; ``leases`` for the
in-flight checks), so every API process (``PCAIL_API_WORKERS``) counts the
same failures.
"""

from __future__ import annotations

import hashlib
import math
import threading
import time

from sqlalchemy import delete, func, select

from pcail_service.db import session_factory
from pcail_service.leases import Leases
from pcail_service.models import LoginFailure


class Throttle:
    """Failure counts and lockouts of one kind of key."""

    def __init__(
        self, url: str, kind: str, free: int, base_s: float, window_s: float
    ) -> None:
        self.factory = session_factory(url)
        self.kind = kind
        self.free = free
        self.base_s = base_s
        self.window_s = window_s

    def _key(self, key: str) -> str:
        """A digest: any text (NUL, lone surrogates, any length) is a valid key,
        and the table holds no email or address in the clear."""
        raw = f"{self.kind}:{key}".encode("utf-8", "surrogatepass")
        return hashlib.sha256(raw).hexdigest()

    def retry_after(self, key: str, now: float | None = None) -> float:
        """Seconds until ``key`` may try again (0: now)."""
        now = time.time() if now is None else now
        with self.factory() as session:
            count, last = session.execute(
                select(func.count(), func.max(LoginFailure.at)).where(
                    LoginFailure.key == self._key(key),
                    LoginFailure.at > now - self.window_s,
                )
            ).one()
        over = count - self.free
        if over <= 0:
            return 0.0
        lock = min(self.window_s, self.base_s * 2 ** (over - 1))
        return max(0.0, last + lock - now)

    def fail(self, key: str, now: float | None = None) -> None:
        """Count a failure of ``key`` (and forget failures past every window)."""
        now = time.time() if now is None else now
        with self.factory() as session, session.begin():
            session.add(LoginFailure(key=self._key(key), at=now))
            session.execute(
                delete(LoginFailure).where(
                    LoginFailure.key == self._key(key),
                    LoginFailure.at <= now - self.window_s,
                )
            )

    def clear(self, key: str) -> None:
        """Forget ``key``'s failures (a successful login)."""
        with self.factory() as session, session.begin():
            session.execute(
                delete(LoginFailure).where(LoginFailure.key == self._key(key))
            )


class LoginLimiter:
    """The throttles of the login route and the in-flight count per address."""

    def __init__(
        self,
        url: str,
        *,
        account_failures: int = 5,
        client_failures: int = 20,
        lockout_s: float = 30.0,
        window_s: float = 900.0,
        in_flight: int = 4,
    ) -> None:
        self.accounts = Throttle(url, "account", account_failures, lockout_s, window_s)
        self.clients = Throttle(url, "client", client_failures, lockout_s, window_s)
        self.checks = Leases(url, "login", in_flight, ttl_s=60.0)
        self._held: dict[str, list[int]] = {}
        self._lock = threading.Lock()

    def retry_after(self, account: str, client: str) -> int:
        """Whole seconds to wait before this login may be checked (0: now)."""
        wait = max(self.accounts.retry_after(account), self.clients.retry_after(client))
        return math.ceil(wait)

    def enter(self, client: str) -> bool:
        """Take an in-flight slot of ``client``; False when all are taken."""
        lease = self.checks.take(client)
        if lease is None:
            return False
        with self._lock:
            self._held.setdefault(client, []).append(lease)
        return True

    def leave(self, client: str) -> None:
        """Give back an in-flight slot."""
        with self._lock:
            held = self._held.get(client, [])
            lease = held.pop() if held else None
            if not held:
                self._held.pop(client, None)
        if lease is not None:
            self.checks.give_back(lease)

    def failed(self, account: str, client: str) -> None:
        """Count a wrong password (or unknown account)."""
        self.accounts.fail(account)
        self.clients.fail(client)

    def succeeded(self, account: str) -> None:
        """Clear the account's failures."""
        self.accounts.clear(account)
