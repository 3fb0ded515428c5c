"""Databases for the service tests: SQLite files and throwaway PostgreSQL databases."""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator

import pytest

from pcail_service.testing import Api, make_settings, start_api

PG_ADMIN_URL = os.environ.get(
    "PCAIL_TEST_PG_URL", "postgresql://postgres@127.0.0.1:5432/test"
)
REDIS_URL = os.environ.get("PCAIL_TEST_REDIS_URL", "redis://127.0.0.1:6379/0")


def _pg_admin():
    import psycopg

    try:
        return psycopg.connect(PG_ADMIN_URL, autocommit=True, connect_timeout=3)
    except psycopg.OperationalError as exc:
        pytest.skip(f"PostgreSQL not reachable at {PG_ADMIN_URL} ({exc})")


@pytest.fixture
def pg_url() -> Iterator[str]:
    """A fresh, empty PostgreSQL database, dropped afterwards."""
    name = f"pcail_test_{uuid.uuid4().hex[:12]}"
    with _pg_admin() as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    base = PG_ADMIN_URL.rsplit("/", 1)[0]
    url = f"{base}/{name}".replace("postgresql://", "postgresql+psycopg://", 1)
    yield url
    from pcail_service.db import get_engine

    get_engine(url).dispose()
    with _pg_admin() as conn:
        conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


@pytest.fixture
def restart_postgres(pg_url):
    """Ends every connection to the test's PostgreSQL database, as a server
    restart does to the API's pools."""
    name = pg_url.rsplit("/", 1)[1]

    def restart() -> None:
        with _pg_admin() as admin:
            admin.execute(
                "SELECT pg_terminate_backend(pid) FROM pg_stat_activity "
                "WHERE datname = %s AND pid <> pg_backend_pid()",
                (name,),
            )

    return restart


@pytest.fixture
def sqlite_url(tmp_path) -> str:
    """A SQLite database file in the test's temporary folder."""
    return f"sqlite:///{tmp_path / 'pcail.sqlite'}"


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request) -> str:
    """Each test using this runs once on SQLite and once on PostgreSQL."""
    return request.getfixturevalue(
        "sqlite_url" if request.param == "sqlite" else "pg_url"
    )


@pytest.fixture
def pendulum_file(peer_demos) -> str:
    """PN-GAIL's Pendulum mixture (five 200-step trajectories)."""
    return str(peer_demos / "pn-gail" / "Pendulum-v1_mixture.npy")


@pytest.fixture
def api(tmp_path, sqlite_url) -> Iterator[Api]:
    """The service on SQLite with the filesystem broker (no worker)."""
    service = start_api(make_settings(tmp_path, sqlite_url))
    with service.client:
        yield service


@pytest.fixture(autouse=True)
def _cheap_password_hashes(monkeypatch) -> None:
    """Argon2 at its minimum cost: the tests check behaviour, not hash strength."""
    from argon2 import PasswordHasher

    from pcail_service import security

    monkeypatch.setattr(
        security, "_hasher", PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
    )
