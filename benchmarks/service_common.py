"""Shared set-up of the service benchmarks: throwaway databases and servers."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
import uuid
from collections.abc import Iterator
from pathlib import Path

import httpx

from pcail.data.fetch import peer_demos_root
from pcail_service.loadtest.bench import database as fresh_database
from pcail_service.loadtest.bench import free_port as free_port  # re-exported

ROOT = Path(__file__).resolve().parents[1]
PENDULUM = peer_demos_root() / "pn-gail/Pendulum-v1_mixture.npy"  # pcail data fetch
REDIS = os.environ.get("PCAIL_BENCH_REDIS_URL", "redis://127.0.0.1:6379/14")


@contextlib.contextmanager
def database(kind: str) -> Iterator[str]:
    """A fresh SQLite file or PostgreSQL database URL, removed afterwards
    (``pcail bench service``'s, in a temporary folder of its own)."""
    with tempfile.TemporaryDirectory() as tmp, fresh_database(kind, Path(tmp)) as url:
        yield url


def service_env(
    data_dir: Path, db_url: str, broker: str, **extra: str
) -> dict[str, str]:
    """Environment of a service under ``data_dir`` with a known admin password."""
    return {
        **os.environ,
        "PCAIL_DATA_DIR": str(data_dir),
        "PCAIL_DATABASE_URL": db_url,
        "PCAIL_BROKER_URL": broker,
        "PCAIL_ADMIN_PASSWORD": "bench-password",
        "PCAIL_DATASET_ROOTS": json.dumps([str(data_dir), str(PENDULUM.parents[1])]),
        "PCAIL_TASK_QUEUE": f"bench-{uuid.uuid4().hex[:8]}",
        "OMP_NUM_THREADS": "1",
        **extra,
    }


@contextlib.contextmanager
def process(
    args: list[str], env: dict[str, str], log: Path
) -> Iterator[subprocess.Popen]:
    """A child process (its own session), killed with its children afterwards."""
    proc = subprocess.Popen(
        args,
        env=env,
        stdout=log.open("wb"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        yield proc
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, 9)
        proc.wait()


def setup(env: dict[str, str]) -> None:
    """Migrations, admin, bundled datasets."""
    subprocess.run(
        [sys.executable, "-m", "pcail_service", "setup"],
        env=env,
        check=True,
        capture_output=True,
    )


def login(url: str, timeout: float = 60.0) -> str:
    """An admin token, once the API answers."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            r = httpx.post(
                f"{url}/api/v1/auth/login",
                data={"username": "admin@localhost", "password": "bench-password"},
            )
            r.raise_for_status()
            return r.json()["access_token"]
        except httpx.TransportError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.3)
