"""A real service for worker tests: migrated database, API in-process, Celery worker
subprocess, on the embedded stack (SQLite + filesystem broker) or the distributed
one (PostgreSQL + Redis)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

from pcail_service.testing import Api, make_settings, start_api
from tests.pcail_service.conftest import (  # noqa: F401  (fixtures)
    REDIS_URL,
    _cheap_password_hashes,
    pendulum_file,
    pg_url,
    sqlite_url,
)

FAST = {
    "heartbeat_s": 0.5,
    "heartbeat_timeout_s": 3.0,
    "reaper_interval_s": 0.5,
    "broker_poll_s": 0.1,
    "sse_poll_s": 0.2,
}


def _env(settings) -> dict[str, str]:
    env = dict(os.environ)
    for name, value in settings.model_dump().items():
        if value is None or value == [] or name == "admin_password":
            continue
        if isinstance(value, list):
            value = json.dumps([str(v) for v in value])
        env[f"PCAIL_{name.upper()}"] = str(value)
    env["OMP_NUM_THREADS"] = "1"
    return env


class Worker:
    """One Celery worker process group (killable like a machine dying)."""

    def __init__(self, settings, log: Path) -> None:
        from pcail_service.server import worker_command

        self.settings = settings
        self.log = log
        self.proc = subprocess.Popen(
            worker_command(settings, f"w{uuid.uuid4().hex[:6]}"),
            env=_env(settings),
            stdout=log.open("ab"),
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )

    def kill9(self) -> None:
        """SIGKILL the whole worker (main process and its child) at once."""
        os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait(timeout=10)

    def stop(self) -> None:
        """End the worker at test teardown (its run, if any, is over or moot)."""
        if self.proc.poll() is None:
            self.kill9()


class Stack:
    """The API client plus the worker(s) serving it."""

    def __init__(self, api: Api, tmp_path: Path) -> None:
        self.api = api
        self.tmp_path = tmp_path
        self.workers: list[Worker] = []

    def start_worker(self) -> Worker:
        worker = Worker(self.api.settings, self.tmp_path / "worker.log")
        self.workers.append(worker)
        return worker

    def wait(self, run_id: int, until, timeout: float = 120.0) -> dict:
        """Poll the run until ``until(run)`` holds; fail with the worker log."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            run = self.api.call("GET", f"/runs/{run_id}").json()
            if until(run):
                return run
            time.sleep(0.2)
        log = (self.tmp_path / "worker.log").read_text()[-4000:]
        pytest.fail(f"run {run_id} stuck at {run['status']}; worker log:\n{log}")

    def wait_status(self, run_id: int, *statuses: str, timeout: float = 120.0) -> dict:
        return self.wait(run_id, lambda r: r["status"] in statuses, timeout)


def _stack(tmp_path: Path, url: str, **changes) -> Iterator[Stack]:
    settings = make_settings(tmp_path, url, **FAST, **changes)
    api = start_api(settings)
    stack = Stack(api, tmp_path)
    with api.client:
        try:
            yield stack
        finally:
            for worker in stack.workers:
                worker.stop()


@pytest.fixture
def embedded(tmp_path, sqlite_url) -> Iterator[Stack]:  # noqa: F811
    """SQLite, the filesystem broker, local artifacts."""
    yield from _stack(tmp_path, sqlite_url)


@pytest.fixture
def distributed(tmp_path, pg_url) -> Iterator[Stack]:  # noqa: F811
    """PostgreSQL and Redis (a queue of its own on a spare Redis database)."""
    import redis

    broker = REDIS_URL.rsplit("/", 1)[0] + "/13"
    try:
        redis.Redis.from_url(broker, socket_connect_timeout=2).ping()
    except redis.RedisError as exc:
        pytest.skip(f"Redis not reachable at {broker} ({exc})")
    yield from _stack(
        tmp_path, pg_url, broker_url=broker, task_queue=f"pcail-{uuid.uuid4().hex[:8]}"
    )


@pytest.fixture
def moto_s3(monkeypatch) -> Iterator[str]:
    """An S3 endpoint on loopback (moto's server) with a bucket ``pcail``."""
    import boto3
    from moto.server import ThreadedMotoServer

    for var in ("AWS_ACCESS_KEY_ID", "AWS_SECRET_ACCESS_KEY"):
        monkeypatch.setenv(var, "testing")
    server = ThreadedMotoServer(ip_address="127.0.0.1", port=0, verbose=False)
    server.start()
    host, port = server.get_host_and_port()
    endpoint = f"http://{host}:{port}"
    boto3.client("s3", endpoint_url=endpoint, region_name="us-east-1").create_bucket(
        Bucket="pcail"
    )
    yield endpoint
    server.stop()


@pytest.fixture
def embedded_s3(tmp_path, sqlite_url, moto_s3) -> Iterator[Stack]:  # noqa: F811
    """The embedded stack with artifacts in S3 instead of on local disk."""
    yield from _stack(tmp_path, sqlite_url, s3_bucket="pcail", s3_endpoint_url=moto_s3)
