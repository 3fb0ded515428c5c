"""Engines and sessions: one engine per database URL, SQLite tuned for two writers."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.orm import Session, sessionmaker


def _sqlite_pragmas(dbapi_connection: Any, _record: Any) -> None:
    """WAL lets the API read while a worker writes; foreign keys are off by default."""
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.execute("PRAGMA synchronous=NORMAL")
    cursor.execute("PRAGMA busy_timeout=30000")
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.close()


_engine_urls: set[tuple[str, bool]] = set()


@dataclass(frozen=True)
class PoolLimits:
    """How many connections the request engine of this process holds (no
    overflow beyond ``size``), and how long a checkout of any engine waits
    for one."""

    size: int = 5
    timeout_s: float = 30.0


_pool = PoolLimits()


def configure_pool(limits: PoolLimits) -> None:
    """Make this process's engines with ``limits`` (the API calls it with its
    settings before it serves); engines made with other limits are dropped."""
    global _pool
    if limits != _pool:
        _pool = limits
        forget_engines(close=True)


SHORT_POOL_SIZE = 3
"""Connections of a process's engine for short sessions (``get_engine(url)``)."""


@lru_cache(maxsize=8)
def get_engine(url: str, requests: bool = False) -> Engine:
    """The engine of a database URL, made once per process.

    Args:
        url: A SQLAlchemy URL (``sqlite:///...`` or ``postgresql+psycopg://...``).
        requests: The API's request engine, for ``pcail_service.deps.get_db``
            alone: ``PoolLimits.size`` connections. A request's session holds
            its connection across several thread-pool hops, so ``get_db``
            admits only as many requests at once as this pool has
            connections, and none waits for a connection while holding a
            thread another one needs. Without it: the engine of every session
            opened and closed within one call (the token check of a body, the
            login throttle, stream leases and polls, run feeds, the reaper,
            the workers), :data:`SHORT_POOL_SIZE` connections, which no
            request's session can take.

    Returns:
        The engine; SQLite connections get WAL, a busy timeout and foreign keys.
    """
    _engine_urls.add((url, requests))
    limits: dict[str, Any] = {
        "pool_size": _pool.size if requests else SHORT_POOL_SIZE,
        "max_overflow": 0,
        "pool_timeout": _pool.timeout_s,
    }
    if url.startswith("sqlite"):
        engine = create_engine(
            url,
            connect_args={"check_same_thread": False, "timeout": 30},
            **limits,
        )
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    return create_engine(url, pool_pre_ping=True, **limits)


@lru_cache(maxsize=8)
def session_factory(url: str) -> sessionmaker[Session]:
    """Short sessions (opened and closed within one call) of a database URL."""
    return sessionmaker(get_engine(url), expire_on_commit=False)


@lru_cache(maxsize=16)
def request_session_factory(url: str, reads: bool) -> sessionmaker[Session]:
    """Sessions of API requests, on the request engine. A request that only
    reads (``reads``: GET, HEAD) gets one in autocommit, so a read is its
    statements alone, without the BEGIN and the ROLLBACK that a transaction
    costs PostgreSQL in round trips; what it writes (a cached answer)
    commits statement by statement. Other requests get a transaction.
    """
    engine = get_engine(url, requests=True)
    if reads:
        engine = engine.execution_options(isolation_level="AUTOCOMMIT")
    return sessionmaker(engine, expire_on_commit=False)


@contextmanager
def session_scope(url: str) -> Iterator[Session]:
    """A session that commits on success and rolls back on error."""
    with session_factory(url)() as session, session.begin():
        yield session


def forget_engines(close: bool = False) -> None:
    """Drop this process's engines; the next use makes new ones.

    A forked worker process must neither use nor close the connections (and
    locks) it inherited (``close=False``, the parent's stay open); a process
    whose pool limits change closes its own.
    """
    for url, requests in list(_engine_urls):
        get_engine(url, requests).dispose(close=close)
    _engine_urls.clear()
    get_engine.cache_clear()
    session_factory.cache_clear()
    request_session_factory.cache_clear()
