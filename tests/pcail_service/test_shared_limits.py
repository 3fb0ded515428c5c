"""Limits hold across API processes: the login throttle and the stream cap are
in the database, so two processes (or ``PCAIL_API_WORKERS`` workers) count
the same failures and the same open streams.

Each test starts real ``python -m pcail_service api`` processes on one database
(SQLite and PostgreSQL) and alternates its requests between them; with the
state in each process's memory, neither would ever lock or refuse.
"""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator

import httpx
import pytest

from pcail_service.db import session_factory
from pcail_service.models import Run
from pcail_service.server import prepare
from pcail_service.testing import make_settings

ADMIN = {"username": "admin@localhost", "password": "admin-password"}


def _port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@contextlib.contextmanager
def _apis(settings, count: int, workers: int = 1, **env: str) -> Iterator[list]:
    """``count`` API processes (each of ``workers`` workers) on one database:
    their URLs, then their processes."""
    procs, urls = [], []
    for _ in range(count):
        port = _port()
        proc = subprocess.Popen(
            [sys.executable, "-m", "pcail_service", "api"],
            env={
                **os.environ,
                "PCAIL_DATA_DIR": str(settings.data_dir),
                "PCAIL_DATABASE_URL": settings.sqlalchemy_url,
                "PCAIL_BROKER_URL": settings.broker_url,
                "PCAIL_PORT": str(port),
                "PCAIL_API_WORKERS": str(workers),
                "PCAIL_REAPER_INTERVAL_S": "0",
                **env,
            },
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        procs.append(proc)
        urls.append(f"http://127.0.0.1:{port}/api/v1")
    try:
        for url in urls:
            deadline = time.monotonic() + 90
            while True:
                try:
                    httpx.get(f"{url}/health", timeout=5)
                    break
                except httpx.TransportError:
                    assert time.monotonic() < deadline, f"{url} did not start"
                    time.sleep(0.3)
        yield [*urls, *procs]
    finally:
        for proc in procs:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, 15)
        for proc in procs:
            proc.wait(timeout=30)


@pytest.fixture
def settings(tmp_path, db_url):
    made = make_settings(tmp_path, db_url)
    prepare(made)
    return made


def test_a_login_lockout_holds_across_processes(settings) -> None:
    with _apis(settings, 2, PCAIL_LOGIN_LOCKOUT_S="60") as (a, b, *_):
        wrong = {**ADMIN, "password": "not-the-password"}
        answers = [
            httpx.post(
                f"{(a, b)[i % 2]}/auth/login", data=wrong, timeout=30
            ).status_code
            for i in range(6)
        ]
        assert answers == [401] * 6  # three failures in each process
        for url in (a, b):  # the sixth failure locked the account everywhere
            locked = httpx.post(f"{url}/auth/login", data=ADMIN, timeout=30)
            assert locked.status_code == 429, locked.text
            assert 50 <= int(locked.headers["Retry-After"]) <= 60


def test_the_stream_cap_holds_across_processes(settings) -> None:
    with session_factory(settings.sqlalchemy_url)() as session:
        run = Run(algo="bc", env_id="Pendulum-v1", config={}, status="running")
        session.add(run)
        session.commit()
        run_id = run.id
    with _apis(settings, 2, PCAIL_SSE_STREAMS_PER_USER="2") as (a, b, *_):
        token = httpx.post(f"{a}/auth/login", data=ADMIN, timeout=30).json()
        headers = {"Authorization": f"Bearer {token['access_token']}"}
        with httpx.Client(timeout=30, headers=headers) as client:
            opened = []
            for url in (a, b):
                request = client.build_request("GET", f"{url}/runs/{run_id}/events")
                opened.append(client.send(request, stream=True))
            assert [s.status_code for s in opened] == [200, 200]
            for url in (a, b):
                request = client.build_request("GET", f"{url}/runs/{run_id}/events")
                over = client.send(request, stream=True)
                assert over.status_code == 429
                over.read()
                assert "2 event streams open" in over.json()["detail"]
                over.close()
            opened.pop().close()  # a slot comes free in every process
            deadline = time.monotonic() + 10
            while True:
                request = client.build_request("GET", f"{a}/runs/{run_id}/events")
                again = client.send(request, stream=True)
                if again.status_code == 200:
                    break
                again.close()
                assert time.monotonic() < deadline, "the closed stream kept its slot"
                time.sleep(0.2)
            again.close()
            for stream in opened:
                stream.close()


def test_api_workers_run_as_separate_processes(settings) -> None:
    psutil = pytest.importorskip("psutil")
    with _apis(settings, 1, workers=2) as (url, proc):
        answers = {httpx.get(f"{url}/health", timeout=30).status_code for _ in range(6)}
        assert answers <= {200, 503}  # 503: no Celery worker here, still answered
        children = psutil.Process(proc.pid).children(recursive=True)
        workers = [p for p in children if "spawn_main" in " ".join(p.cmdline())]
        assert len(workers) == 2
