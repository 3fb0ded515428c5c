"""Starting the service's processes: the embedded all-in-one server, the API
alone (uvicorn serving :func:`pcail_service.main.create_app`), a worker.

``python -m pcail_service serve`` (what ``make run`` starts) applies the
migrations, creates the first admin, registers the bundled datasets, starts
one Celery worker subprocess (restarted when it dies) and the API
(``PCAIL_API_WORKERS`` processes, default one per core), and prints the
URL. Ctrl-C or SIGTERM stops both.
"""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

from pcail_service import bootstrap, migrate, suite_datasets
from pcail_service.db import session_factory
from pcail_service.settings import Settings
from pcail_service.supervisor import Supervisor


def prepare(settings: Settings) -> str | None:
    """Migrate, create the first admin, register bundled and suite datasets.

    The data dir and the SQLite file are made readable by this user only.

    Returns:
        A one-time admin password when one was generated.
    """
    private_data_dir(settings)
    migrate.upgrade(settings.sqlalchemy_url)
    private_database(settings)
    with session_factory(settings.sqlalchemy_url)() as session:
        password = bootstrap.ensure_admin(session, settings)
        bootstrap.register_bundled(session, settings)
        if settings.suite_datasets:
            suite_datasets.register_suite_datasets(session, settings)
    return password


def private_data_dir(settings: Settings) -> None:
    """Create the data dir as ``0700`` and keep new files private (umask 077)."""
    os.umask(0o077)
    settings.data_dir.mkdir(mode=0o700, parents=True, exist_ok=True)
    settings.data_dir.chmod(0o700)


def private_database(settings: Settings) -> None:
    """``chmod 600`` the SQLite database and its WAL files (if SQLite)."""
    url = settings.sqlalchemy_url
    if not url.startswith("sqlite:///"):
        return
    path = Path(url.removeprefix("sqlite:///"))
    for name in (path, Path(f"{path}-wal"), Path(f"{path}-shm")):
        if name.exists():
            name.chmod(0o600)


def worker_command(settings: Settings, name: str = "worker") -> list[str]:
    """The command line of one Celery worker (one process, one run at a time)."""
    return [
        sys.executable,
        "-m",
        "celery",
        "-A",
        "pcail_workers.celery_app",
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
    print(sign_in_help(settings, url, first_start=password is not None), flush=True)


def sign_in_help(settings: Settings, url: str, *, first_start: bool) -> str:
    """How to sign in, printed at every start."""
    how = (
        "with the one-time password above; the dashboard asks for a new one"
        if first_start
        else "with the admin's password (PCAIL_ADMIN_PASSWORD, or the one you set "
        "after the first start)"
    )
    return (
        f"Sign in: open {url}/ and sign in as {settings.admin_email} {how}. "
        f"Add users on the dashboard's Users page ({url}/users, admins only) "
        'or with POST /api/v1/users (docs/api.md, "Users").'
    )


def serve_api(settings: Settings) -> None:
    """Run the API until interrupted: in this process, or in
    ``PCAIL_API_WORKERS`` uvicorn worker processes sharing the port (each
    builds the app from the environment's settings)."""
    import uvicorn

    from pcail_service.main import create_app

    if settings.api_processes > 1:
        uvicorn.run(
            "pcail_service.main:create_app",
            factory=True,
            workers=settings.api_processes,
            host=settings.host,
            port=settings.port,
            log_level="info",
        )
        return
    uvicorn.run(
        create_app(settings), host=settings.host, port=settings.port, log_level="info"
    )


def _exit_on_sigterm(signum: int, _frame: object) -> None:
    raise SystemExit(128 + signum)


def serve_embedded(settings: Settings) -> None:
    """API plus one supervised worker subprocess; Ctrl-C or SIGTERM stops both.

    uvicorn handles SIGTERM itself and, after its graceful shutdown, restores
    the previous handler and raises the signal again: the handler installed
    here turns that into ``SystemExit``, so the ``finally`` stops the worker
    (within ``PCAIL_SHUTDOWN_GRACE_S``) instead of the process dying with the
    worker left behind.
    """
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    supervisor = Supervisor(worker_command(settings), grace_s=settings.shutdown_grace_s)
    try:
        password = prepare(settings)
        supervisor.start()
        print_banner(settings, password)
        serve_api(settings)
    finally:
        supervisor.stop()
