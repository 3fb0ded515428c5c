"""The command line of ``python -m pcail_service`` (``__main__.py``): serve
(embedded), api, worker, migrate, setup, create-admin, openapi; the processes
are started by :mod:`pcail_service.server`."""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from pathlib import Path

from pcail_service.settings import Settings


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m pcail_service",
        description="PCAIL run service. Every setting is also a PCAIL_* variable.",
    )
    parser.add_argument(
        "--data-dir", help="PCAIL_DATA_DIR: where the embedded stack writes"
    )
    parser.add_argument("--host", help="PCAIL_HOST")
    parser.add_argument("--port", type=int, help="PCAIL_PORT")
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("serve", help="migrations, admin, bundled data, API + one worker")
    sub.add_parser("api", help="the API alone (the distributed stack)")
    sub.add_parser("worker", help="one Celery worker (the distributed stack)")
    sub.add_parser("migrate", help="apply the database migrations")
    sub.add_parser(
        "setup",
        help="migrations, first admin (printing a one-time password), bundled data",
    )
    admin = sub.add_parser(
        "create-admin", help="create an admin and print a one-time password"
    )
    admin.add_argument("--email", required=True)
    schema = sub.add_parser(
        "openapi", help="write the API's OpenAPI schema (frontend/openapi.json)"
    )
    schema.add_argument("path", help="file to write")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    args = _parser().parse_args(argv)
    for flag, var in (("data_dir", "DATA_DIR"), ("host", "HOST"), ("port", "PORT")):
        if getattr(args, flag) is not None:
            os.environ[f"PCAIL_{var}"] = str(getattr(args, flag))
    command = args.command or "serve"
    if command == "openapi":
        from pcail_service import openapi

        openapi.dump(Path(args.path))
        return 0
    settings = Settings()
    from pcail_service import server

    if command in ("api", "worker", "setup"):
        from pcail_service.example_secrets import refuse_example_secrets

        refuse_example_secrets(settings, os.environ)

    if command == "serve":
        server.serve_embedded(settings)
    elif command == "api":
        server.serve_api(settings)
    elif command == "worker":
        command_line = server.worker_command(settings)
        os.execv(command_line[0], command_line)
    elif command == "migrate":
        from pcail_service import migrate

        migrate.upgrade(settings.sqlalchemy_url)
    elif command == "setup":
        server.print_banner(settings, server.prepare(settings))
    elif command == "create-admin":
        return _create_admin(settings, args.email)
    return 0


def _create_admin(settings: Settings, email: str) -> int:
    from sqlalchemy import func, select

    from pcail_service.db import session_factory
    from pcail_service.models import Role, User
    from pcail_service.security import hash_password, one_time_password

    email = email.lower()
    with session_factory(settings.sqlalchemy_url)() as session:
        if session.scalar(select(User.id).where(func.lower(User.email) == email)):
            print(f"{email} exists already")
            return 1
        password = one_time_password()
        session.add(
            User(
                email=email,
                full_name="Administrator",
                role=Role.admin.value,
                password_hash=hash_password(password),
                must_change_password=True,
            )
        )
        session.commit()
    print(
        f"admin {email} created; one-time password: {password} "
        "(to be replaced at the first sign-in)"
    )
    return 0
