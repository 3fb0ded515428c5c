"""Engines and sessions: one engine per database URL, SQLite tuned for two writers."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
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


_engine_urls: set[str] = set()


@lru_cache(maxsize=8)
def get_engine(url: str) -> Engine:
    """The engine of a database URL, made once per process.

    Args:
        url: A SQLAlchemy URL (``sqlite:///...`` or ``postgresql+psycopg://...``).

    Returns:
        The engine; SQLite connections get WAL, a busy timeout and foreign keys.
    """
    _engine_urls.add(url)
    if url.startswith("sqlite"):
        engine = create_engine(
            url, connect_args={"check_same_thread": False, "timeout": 30}
        )
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    return create_engine(url, pool_pre_ping=True, pool_size=10, max_overflow=20)


@lru_cache(maxsize=8)
def session_factory(url: str) -> sessionmaker[Session]:
    """The session factory bound to a database URL."""
    return sessionmaker(get_engine(url), expire_on_commit=False)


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


def forget_engines() -> None:
    """Drop inherited engines in a forked child, leaving the parent's connections.

    A forked worker process must neither use nor close the connections (and
    locks) it inherited: it starts with fresh engines.
    """
    for url in list(_engine_urls):
        get_engine(url).dispose(close=False)
    _engine_urls.clear()
    get_engine.cache_clear()
    session_factory.cache_clear()
    read_session_factory.cache_clear()
