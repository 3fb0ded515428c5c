"""Apply and revert the Alembic migrations from code (start-up, tests, setup)."""

from __future__ import annotations

from pathlib import Path

from alembic.config import Config

from alembic import command

PACKAGE = Path(__file__).resolve().parent


def migrations_dir() -> Path:
    """The migrations: ``backend/migrations`` in an installed wheel (setup.py
    ships ``alembic/`` there), else the checkout's ``alembic/``.

    Raises:
        FileNotFoundError: When neither holds ``env.py`` and ``versions/``.
    """
    candidates = (PACKAGE / "migrations", PACKAGE.parent / "alembic")
    for folder in candidates:
        if (folder / "env.py").is_file() and (folder / "versions").is_dir():
            return folder
    raise FileNotFoundError(
        f"no migrations in {' or '.join(map(str, candidates))}: reinstall pcail"
    )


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
