"""Login throttling: per account and per client address, with back-off.

Each key (an email, a client address) may fail ``free`` times within
``window_s``; every failure after that locks the key for ``base_s`` seconds,
doubled per further failure up to ``window_s``. A success clears the
account's count (not the address's). At most ``in_flight`` logins of one
address are checked at a time; more are refused at once. Locked and
refused attempts are answered 429 with ``Retry-After`` and never reach the
password hash. State is in memory, per API process, and bounded in size.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field

MAX_KEYS = 50_000
"""Keys kept at most; the oldest are dropped first."""


@dataclass
class _Key:
    failures: list[float] = field(default_factory=list)
    locked_until: float = 0.0


class Throttle:
    """Failure counts and lockouts of one kind of key."""

    def __init__(self, free: int, base_s: float, window_s: float) -> None:
        self.free = free
        self.base_s = base_s
        self.window_s = window_s
        self._keys: dict[str, _Key] = {}
        self._lock = threading.Lock()

    def retry_after(self, key: str, now: float | None = None) -> float:
        """Seconds until ``key`` may try again (0: now)."""
        now = time.monotonic() if now is None else now
        with self._lock:
            entry = self._keys.get(key)
            return max(0.0, entry.locked_until - now) if entry else 0.0

    def fail(self, key: str, now: float | None = None) -> None:
        """Count a failure of ``key``; lock it once past its free failures."""
        now = time.monotonic() if now is None else now
        with self._lock:
            entry = self._keys.pop(key, None) or _Key()
            self._keys[key] = entry  # most recent last
            entry.failures = [t for t in entry.failures if now - t < self.window_s]
            entry.failures.append(now)
            over = len(entry.failures) - self.free
            if over > 0:
                lock = min(self.window_s, self.base_s * 2 ** (over - 1))
                entry.locked_until = now + lock
            while len(self._keys) > MAX_KEYS:
                self._keys.pop(next(iter(self._keys)))

    def clear(self, key: str) -> None:
        """Forget ``key``'s failures (a successful login)."""
        with self._lock:
            self._keys.pop(key, None)


class LoginLimiter:
    """The throttles of the login route and the in-flight count per address."""

    def __init__(
        self,
        *,
        account_failures: int = 5,
        client_failures: int = 20,
        lockout_s: float = 30.0,
        window_s: float = 900.0,
        in_flight: int = 4,
    ) -> None:
        self.accounts = Throttle(account_failures, lockout_s, window_s)
        self.clients = Throttle(client_failures, lockout_s, window_s)
        self.in_flight = in_flight
        self._busy: dict[str, int] = {}
        self._lock = threading.Lock()

    def retry_after(self, account: str, client: str) -> int:
        """Whole seconds to wait before this login may be checked (0: now)."""
        wait = max(self.accounts.retry_after(account), self.clients.retry_after(client))
        return math.ceil(wait)

    def enter(self, client: str) -> bool:
        """Take an in-flight slot of ``client``; False when all are taken."""
        with self._lock:
            if self._busy.get(client, 0) >= self.in_flight:
                return False
            self._busy[client] = self._busy.get(client, 0) + 1
            return True

    def leave(self, client: str) -> None:
        """Give back an in-flight slot."""
        with self._lock:
            left = self._busy.get(client, 1) - 1
            if left > 0:
                self._busy[client] = left
            else:
                self._busy.pop(client, None)

    def failed(self, account: str, client: str) -> None:
        """Count a wrong password (or unknown account)."""
        self.accounts.fail(account)
        self.clients.fail(client)

    def succeeded(self, account: str) -> None:
        """Clear the account's failures."""
        self.accounts.clear(account)
