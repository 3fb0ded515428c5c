"""The distributed stack refuses to start with secrets anyone can read.

``docker-compose.yml`` has no default passwords; ``.env.example`` shows the
variables with placeholder values. A service started by ``api``, ``worker``
or ``setup`` whose database URL, object-store secret or admin password is
one of those placeholders (or another well-known default) exits with a
message naming the variable, unless ``PCAIL_DEV_MODE`` is set (a machine
nobody else can reach; docs/deploy.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from urllib.parse import urlsplit

from pcail_service.settings import Settings

EXAMPLE_SECRETS = frozenset(
    {
        "pcail",
        "pcail-secret",
        "postgres",
        "password",
        "change-me",
        "change-me-too",
        "change-me-admin",
        "minioadmin",
    }
)
"""Placeholders of ``.env.example`` and defaults of the images it uses."""


class ExampleSecret(SystemExit):
    """Raised (the process exits 1 with its message) for an example secret."""


def example_secrets(settings: Settings, environ: Mapping[str, str]) -> list[str]:
    """The variables whose value is an example secret."""
    found = []
    password = (
        urlsplit(settings.database_url).password if settings.database_url else None
    )
    if password in EXAMPLE_SECRETS:
        found.append("PCAIL_DATABASE_URL (its password)")
    for name in ("AWS_SECRET_ACCESS_KEY", "POSTGRES_PASSWORD", "MINIO_ROOT_PASSWORD"):
        if environ.get(name) in EXAMPLE_SECRETS:
            found.append(name)
    if settings.admin_password.get_secret_value() in EXAMPLE_SECRETS:
        found.append("PCAIL_ADMIN_PASSWORD")
    return found


def refuse_example_secrets(settings: Settings, environ: Mapping[str, str]) -> None:
    """Exit unless no secret is an example one or ``PCAIL_DEV_MODE`` is set.

    Raises:
        ExampleSecret: Naming the variables to change.
    """
    found = example_secrets(settings, environ)
    if found and not settings.dev_mode:
        raise ExampleSecret(
            "refusing to start: "
            + ", ".join(found)
            + " still has an example value; set real secrets (docs/deploy.md), or "
            "PCAIL_DEV_MODE=1 on a machine nobody else can reach"
        )
