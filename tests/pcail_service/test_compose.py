"""docker-compose.yml is a valid distributed stack (`docker-compose config`)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(
    shutil.which("docker-compose") is None,
    reason="docker-compose binary absent (Debian package docker-compose)",
)
def test_compose_file_is_valid_and_complete() -> None:
    env = {
        **os.environ,
        "PCAIL_ADMIN_PASSWORD": "not-a-default",
        "POSTGRES_PASSWORD": "a-real-db-secret",
        "MINIO_ROOT_PASSWORD": "a-real-store-secret",
    }
    out = subprocess.run(
        ["docker-compose", "-f", str(ROOT / "docker-compose.yml"), "config"],
        capture_output=True,
        text=True,
        env=env,
        check=True,
        timeout=60,
    ).stdout
    services = yaml.safe_load(out)["services"]
    assert {"postgres", "redis", "minio", "setup", "api", "worker"} <= set(services)
    for name in ("postgres", "redis", "minio", "api", "worker"):
        assert "healthcheck" in services[name], name
    assert services["api"]["depends_on"]["setup"]["condition"] == (
        "service_completed_successfully"
    )
    worker_env = services["worker"]["environment"]
    assert worker_env["PCAIL_BROKER_URL"].startswith("redis://")
    assert worker_env["PCAIL_DATABASE_URL"].startswith("postgresql")
    assert worker_env["PCAIL_S3_BUCKET"]
    assert "ports" not in services["worker"]
    assert services["worker"]["restart"] == "unless-stopped"
    assert services["setup"]["environment"]["PCAIL_ADMIN_PASSWORD"] == "not-a-default"
    assert (ROOT / services["api"]["build"]["dockerfile"]).is_file()


@pytest.mark.skipif(
    shutil.which("docker-compose") is None,
    reason="docker-compose binary absent (Debian package docker-compose)",
)
def test_compose_file_has_no_default_secrets(tmp_path) -> None:
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("POSTGRES_PASSWORD", "MINIO_ROOT_PASSWORD")
    }
    refused = subprocess.run(
        ["docker-compose", "-f", str(ROOT / "docker-compose.yml"), "config"],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,  # no .env here
        timeout=60,
    )
    assert refused.returncode != 0
    assert "set POSTGRES_PASSWORD" in refused.stderr + refused.stdout
    text = (ROOT / "docker-compose.yml").read_text()
    assert "pcail-secret" not in text and ":-pcail}@" not in text


def test_deploy_doc_lists_every_setting() -> None:
    from pcail_service.settings import Settings

    text = (ROOT / "docs" / "deploy.md").read_text()
    missing = [n for n in Settings.model_fields if f"`PCAIL_{n.upper()}`" not in text]
    assert missing == []
