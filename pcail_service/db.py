"""Engines and sessions: one engine per database URL, SQLite tuned for two writers."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.exc import DisconnectionError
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
        The engine; SQLite connections get WAL, a busy timeout and foreign
        keys; a server's connections are checked before use after sitting
        idle (:func:`_ping_when_idle`).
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
    engine = create_engine(url, **limits)
    event.listen(engine, "checkin", _returned)
    event.listen(engine, "checkout", _ping_when_idle)
    return engine


IDLE_PING_S = 10.0
"""A pooled connection back in the pool longer than this is pinged before use."""


def _returned(_dbapi_connection: Any, record: Any) -> None:
    record.info["returned_at"] = time.monotonic()


def _ping_when_idle(dbapi_connection: Any, record: Any, _proxy: Any) -> None:
    """Check a connection that has sat in the pool over :data:`IDLE_PING_S`
    (``SELECT 1``) and make a new one if it is dead (a restarted or
    failed-over server; SQLAlchemy retries the checkout on
    ``DisconnectionError``). A connection in steady use is not pinged: a
    ping on every checkout (``pool_pre_ping``) was one round trip in four or
    five of a read's on PostgreSQL. One that dies in use fails its request
    (a 503) and SQLAlchemy drops the pool's other connections."""
    returned = record.info.get("returned_at")
    if returned is None or time.monotonic() - returned < IDLE_PING_S:
        return
    try:
        cursor = dbapi_connection.cursor()
        try:
            cursor.execute("SELECT 1")
        finally:
            cursor.close()
        dbapi_connection.rollback()  # the transaction the driver began for it
    except Exception as error:
        raise DisconnectionError(f"an idle connection is dead: {error}") from error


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
