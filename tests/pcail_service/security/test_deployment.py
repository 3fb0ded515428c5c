"""Deployment defaults (issue 40, item 9): no service starts with the example
secrets outside dev mode, and HTTPS answers carry HSTS.

Before: ``docker-compose.yml`` defaulted every secret (``pcail``,
``pcail-secret``) and the services started with them; no answer carried
``Strict-Transport-Security``.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from fastapi.testclient import TestClient

from pcail_service.example_secrets import example_secrets, refuse_example_secrets
from pcail_service.settings import Settings

ROOT = Path(__file__).resolve().parents[3]


def _example_env() -> dict[str, str]:
    """The variables of ``.env.example``, as docker-compose would pass them."""
    lines = (ROOT / ".env.example").read_text().splitlines()
    values = dict(line.split("=", 1) for line in lines if line and line[0] != "#")
    return {
        "PCAIL_DATABASE_URL": "postgresql+psycopg://pcail:"
        f"{values['POSTGRES_PASSWORD']}@127.0.0.1:1/pcail",
        "AWS_SECRET_ACCESS_KEY": values["MINIO_ROOT_PASSWORD"],
        "PCAIL_ADMIN_PASSWORD": values["PCAIL_ADMIN_PASSWORD"],
    }


def test_the_services_refuse_the_example_secrets(tmp_path) -> None:
    env = {**os.environ, **_example_env(), "PCAIL_DATA_DIR": str(tmp_path)}
    for command in ("api", "worker", "setup"):
        out = subprocess.run(
            [sys.executable, "-m", "pcail_service", command],
            capture_output=True,
            text=True,
            env=env,
            cwd=ROOT,
            timeout=120,
        )
        assert out.returncode == 1, (command, out.returncode, out.stderr[-500:])
        message = out.stderr
        assert "refusing to start" in message and "PCAIL_DATABASE_URL" in message
        assert "AWS_SECRET_ACCESS_KEY" in message and "PCAIL_DEV_MODE" in message


def test_dev_mode_lets_the_example_secrets_through(monkeypatch) -> None:
    for name, value in _example_env().items():
        monkeypatch.setenv(name, value)
    settings = Settings(dev_mode=True)
    assert example_secrets(settings, os.environ)  # they are still example ones
    refuse_example_secrets(settings, os.environ)  # but allowed
    real = Settings(
        database_url="postgresql+psycopg://pcail:Xq9-long-and-random@db/pcail",
        admin_password="a-real-admin-password-5",
    )
    assert example_secrets(real, {"AWS_SECRET_ACCESS_KEY": "Zr7-also-random"}) == []


def test_hsts_only_over_https(api) -> None:
    plain = api.client.get("/api/v1/health")
    assert "strict-transport-security" not in plain.headers
    secure = TestClient(api.client.app, base_url="https://testserver")
    answer = secure.get("/api/v1/health")
    assert answer.headers["strict-transport-security"] == "max-age=31536000"
