"""Password rules and hashing off the request pool.

Rules follow NIST SP 800-63B: at least :data:`MIN_LENGTH` characters, long
passphrases allowed, no composition rules, and a check against a list of
common passwords (``pcail_service/data/common_passwords.txt``) and the account's
own email.

Argon2 needs 64 MiB and a quarter second per hash, so hashing runs on its
own small pool (:data:`HASH_WORKERS` threads): a login flood queues there
and never starves the threads that answer other requests. Refusing an
unknown email verifies against a dummy hash, so it takes as long as
refusing a known one.
"""

from __future__ import annotations

import asyncio
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from pathlib import Path

from pcail_service import security

MIN_LENGTH = 10
MAX_LENGTH = 256
HASH_WORKERS = 2
"""Concurrent argon2 computations (each takes 64 MiB)."""
_pool = ThreadPoolExecutor(max_workers=HASH_WORKERS, thread_name_prefix="argon2")


class WeakPassword(ValueError):
    """A password that the rules refuse; the message says which rule."""


@lru_cache(maxsize=1)
def common_passwords() -> frozenset[str]:
    """The refused common passwords, lower-cased."""
    text = (Path(__file__).parent / "data" / "common_passwords.txt").read_text()
    return frozenset(
        line.strip().lower()
        for line in text.splitlines()
        if line.strip() and not line.startswith("#")
    )


def check(password: str, email: str = "") -> None:
    """Refuse a password that breaks a rule.

    Raises:
        WeakPassword: Naming the rule.
    """
    if len(password) < MIN_LENGTH:
        raise WeakPassword(f"a password needs at least {MIN_LENGTH} characters")
    if len(password) > MAX_LENGTH:
        raise WeakPassword(f"a password has at most {MAX_LENGTH} characters")
    if not password.strip() or len(set(password)) < 3:
        raise WeakPassword("a password must not be one or two repeated characters")
    folded = password.lower()
    if folded in common_passwords():
        raise WeakPassword("this password is in a list of common passwords")
    local = email.lower().partition("@")[0]
    if email and (folded == email.lower() or (len(local) >= 4 and local == folded)):
        raise WeakPassword("a password must not be the account's email")


@lru_cache(maxsize=4)
def _dummy_hash(hasher_id: int) -> str:
    return security.hash_password("not a password of anyone")


async def verify(password: str, password_hash: str | None) -> bool:
    """Whether ``password`` matches; a missing hash costs as much as a real one."""
    target = password_hash or _dummy_hash(id(security._hasher))
    loop = asyncio.get_running_loop()
    ok = await loop.run_in_executor(_pool, security.verify_password, password, target)
    return ok and password_hash is not None


async def hash_(password: str) -> str:
    """The argon2 hash of ``password``, computed on the hashing pool."""
    loop = asyncio.get_running_loop()
    return await loop.run_in_executor(_pool, security.hash_password, password)
