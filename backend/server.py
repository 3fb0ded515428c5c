"""Process management: the embedded all-in-one server, the API alone, a worker.

``python -m backend serve`` (what ``make run`` starts) applies the
migrations, creates the first admin, registers the bundled datasets, starts
one Celery worker subprocess and the API, and prints the URL. Ctrl-C stops
both.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys

from backend import bootstrap, migrate
from backend.db import session_factory
from backend.settings import Settings


def prepare(settings: Settings) -> str | None:
    """Migrate, create the first admin and register bundled datasets.

    Returns:
        A one-time admin password when one was generated.
    """
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    migrate.upgrade(settings.sqlalchemy_url)
    with session_factory(settings.sqlalchemy_url)() as session:
        password = bootstrap.ensure_admin(session, settings)
        bootstrap.register_bundled(session, settings)
    return password


def worker_command(settings: Settings, name: str = "worker") -> list[str]:
    """The command line of one Celery worker (one process, one run at a time)."""
    return [
        sys.executable,
        "-m",
        "celery",
        "-A",
        "workers.celery_app",
        "worker",
        "--pool=prefork",
        "--concurrency=1",
        "--loglevel=INFO",
        f"--queues={settings.task_queue}",
        f"--hostname={name}-{os.getpid()}@%h",
        "--without-gossip",
        "--without-mingle",
    ]


def print_banner(settings: Settings, password: str | None) -> None:
    """Tell the person at the terminal where the service is and how to log in."""
    url = f"http://{settings.host}:{settings.port}"
    print(f"PCAIL run service at {url}  (API docs: {url}/api/v1/docs)", flush=True)
    if password is not None:
        print(
            f"First admin: {settings.admin_email}  one-time password: {password}\n"
            "(shown once; set PCAIL_ADMIN_PASSWORD to choose it instead)",
            flush=True,
        )


def serve_api(settings: Settings) -> None:
    """Run the API in this process until interrupted."""
    import uvicorn

    from backend.main import create_app

    uvicorn.run(
        create_app(settings), host=settings.host, port=settings.port, log_level="info"
    )


def serve_embedded(settings: Settings) -> None:
    """API plus one worker subprocess; Ctrl-C (or SIGTERM) stops both."""
    password = prepare(settings)
    worker = subprocess.Popen(worker_command(settings), start_new_session=True)
    print_banner(settings, password)
    try:
        serve_api(settings)
    finally:
        if worker.poll() is None:
            os.killpg(worker.pid, signal.SIGTERM)
            try:
                worker.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(worker.pid, signal.SIGKILL)
                worker.wait()
