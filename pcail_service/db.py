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
    """How many connections an engine of this process holds (no overflow
    beyond ``size``), and how long a checkout waits for one."""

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


SIDE_POOL_SIZE = 3
"""Connections of the side engine (:func:`side_session_factory`)."""


@lru_cache(maxsize=8)
def get_engine(url: str, side: bool = False) -> Engine:
    """The engine of a database URL, made once per process.

    Args:
        url: A SQLAlchemy URL (``sqlite:///...`` or ``postgresql+psycopg://...``).
        side: The side engine, :data:`SIDE_POOL_SIZE` connections of its own,
            for every session opened and closed within one call (the token
            check of a body, the login throttle, stream leases and polls,
            run feeds, the reaper). The main pool serves the requests'
            sessions alone, which hold a connection across several
            thread-pool hops; ``pcail_service.deps.get_db`` admits only as
            many of them at once as the pool has connections, so none waits
            for a connection while holding a thread another one needs.

    Returns:
        The engine; SQLite connections get WAL, a busy timeout and foreign keys.
    """
    _engine_urls.add((url, side))
    limits: dict[str, Any] = {
        "pool_size": SIDE_POOL_SIZE if side else _pool.size,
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
    """The session factory bound to a database URL."""
    return sessionmaker(get_engine(url), expire_on_commit=False)


@lru_cache(maxsize=8)
def side_session_factory(url: str) -> sessionmaker[Session]:
    """Sessions on the side engine (``get_engine(url, side=True)``)."""
    return sessionmaker(get_engine(url, side=True), expire_on_commit=False)


@lru_cache(maxsize=8)
def read_session_factory(url: str) -> sessionmaker[Session]:
    """Sessions for requests that only read (GET, HEAD): the same pool in
    autocommit, so a read is its statements alone, without the BEGIN and
    the ROLLBACK that a transaction costs PostgreSQL in round trips. What
    such a request writes (a cached answer) commits statement by statement.
    """
    engine = get_engine(url).execution_options(isolation_level="AUTOCOMMIT")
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
    for url, side in list(_engine_urls):
        get_engine(url, side).dispose(close=close)
    _engine_urls.clear()
    get_engine.cache_clear()
    session_factory.cache_clear()
    side_session_factory.cache_clear()
    read_session_factory.cache_clear()
