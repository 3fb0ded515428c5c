"""Databases for the service tests: SQLite files and throwaway PostgreSQL databases."""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator

import pytest

from tests.conftest import PEER_DEMOS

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


def make_settings(tmp_path, url: str, **changes):
    """Settings of a throwaway service under ``tmp_path``."""
    from pcail_service.settings import Settings

    values = {
        "data_dir": tmp_path / "var",
        "database_url": url,
        "admin_password": "admin-password",
        "reaper_interval_s": 0,
        "bundled_datasets_dir": tmp_path / "no-bundled",
        "suite_datasets": False,
        "dataset_roots": [tmp_path, PEER_DEMOS],
        **changes,
    }
    return Settings(**values)


class Api:
    """A TestClient of a migrated service with one user per role."""

    def __init__(self, client, settings) -> None:
        self.client = client
        self.settings = settings
        self.tokens = {}

    def login(self, email: str, password: str) -> str:
        r = self.client.post(
            "/api/v1/auth/login", data={"username": email, "password": password}
        )
        assert r.status_code == 200, r.text
        return r.json()["access_token"]

    def as_(self, role: str) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.tokens[role]}"}

    def call(self, method: str, path: str, role: str = "researcher", **kwargs):
        headers = {**self.as_(role), **kwargs.pop("headers", {})}
        return self.client.request(method, f"/api/v1{path}", headers=headers, **kwargs)


def start_api(settings) -> Api:
    from fastapi.testclient import TestClient

    from pcail_service.main import create_app
    from pcail_service.server import prepare

    prepare(settings)
    client = TestClient(create_app(settings))
    api = Api(client, settings)
    api.tokens["admin"] = api.login(settings.admin_email, "admin-password")
    for role in ("researcher", "labeler"):
        r = api.call(
            "POST",
            "/users",
            "admin",
            json={
                "email": f"{role}@x.org",
                "password": "password-1",
                "role": role,
                "must_change_password": False,
            },
        )
        assert r.status_code == 201, r.text
        api.tokens[role] = api.login(f"{role}@x.org", "password-1")
    return api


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
