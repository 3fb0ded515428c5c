"""Apply and revert the Alembic migrations from code (start-up, tests, setup)."""

from __future__ import annotations

from pathlib import Path

from alembic import command
from alembic.config import Config

PACKAGE = Path(__file__).resolve().parent


def migrations_dir() -> Path:
    """The migrations, ``pcail_service/migrations`` (in the checkout and in an
    installed wheel alike).

    Raises:
        FileNotFoundError: When it holds no ``env.py`` and ``versions/``.
    """
    folder = PACKAGE / "migrations"
    if (folder / "env.py").is_file() and (folder / "versions").is_dir():
        return folder
    raise FileNotFoundError(f"no migrations in {folder}: reinstall pcail")


def alembic_config(url: str) -> Config:
    """The project's Alembic configuration, aimed at ``url``."""
    config = Config()
    config.set_main_option("script_location", str(migrations_dir()))
    config.set_main_option("path_separator", "os")
    config.attributes["url"] = url
    return config


def upgrade(url: str, revision: str = "head") -> None:
    """Migrate the database at ``url`` up to ``revision``."""
    command.upgrade(alembic_config(url), revision)


def downgrade(url: str, revision: str = "base") -> None:
    """Migrate the database at ``url`` down to ``revision``."""
    command.downgrade(alembic_config(url), revision)
