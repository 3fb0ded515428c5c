"""Every setting of the run service, read from ``PCAIL_*`` environment variables.

The defaults are the embedded stack: a SQLite database, kombu's filesystem
broker and artifacts on local disk, all under ``PCAIL_DATA_DIR``. The
distributed stack sets ``PCAIL_DATABASE_URL`` (PostgreSQL),
``PCAIL_BROKER_URL`` (Redis) and ``PCAIL_S3_BUCKET``. ``docs/deploy.md``
lists every setting.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from pcail_service.env_policy import DEFAULT_ALLOWED_ENVS


class Settings(BaseSettings):
    """Service configuration; each field is the variable ``PCAIL_<NAME>``."""

    model_config = SettingsConfigDict(env_prefix="PCAIL_", extra="ignore")

    data_dir: Path = Path("var")
    """Root of everything the embedded stack writes (database, broker, artifacts)."""
    database_url: str = ""
    """SQLAlchemy URL; empty means SQLite at ``<data_dir>/pcail.sqlite``."""
    broker_url: str = ""
    """Celery broker URL; empty means kombu's filesystem transport under data_dir."""
    broker_poll_s: float = 0.2
    """Polling interval of the filesystem broker (seconds)."""
    visibility_timeout_s: int = 7 * 24 * 3600
    """Redis visibility timeout: longer than the longest run, so none is redelivered."""
    task_queue: str = "pcail"
    """Celery queue the training tasks go to."""

    artifacts_dir: Path | None = None
    """Local artifact root; empty means ``<data_dir>/artifacts``."""
    s3_bucket: str = ""
    """S3 bucket for artifacts; set to use an S3-compatible store."""
    s3_endpoint_url: str = ""
    """S3 endpoint (MinIO, moto...); empty means AWS."""
    s3_prefix: str = "pcail/"
    """Key prefix of every artifact in the bucket."""
    s3_region: str = "us-east-1"
    """Region passed to the S3 client."""
    work_dir: Path | None = None
    """Worker scratch directory for run outputs; empty means ``<data_dir>/work``."""

    admin_email: str = "admin@localhost"
    """Email of the first admin, created at start-up when no admin exists."""
    admin_password: SecretStr = SecretStr("")
    """Password of that admin; empty prints a one-time password instead."""
    session_token_hours: float = 12.0
    """Lifetime of a login token."""
    api_token_days_max: int = Field(default=365, ge=1, le=365)
    """Longest lifetime an API token may be given (at most 365 days)."""
    api_tokens_max: int = 50
    """Live API tokens a user may hold at once."""
    api_tokens_outlive_creator: bool = False
    """Let a token make API tokens that outlive it without the caller's password
    (off: a 12-hour session makes a 90-day token only with the password)."""
    login_failures_per_account: int = 5
    """Wrong logins of one email within 15 minutes before it is locked."""
    login_failures_per_client: int = 20
    """Wrong logins from one address within 15 minutes before it is locked."""
    login_lockout_s: float = 30.0
    """First lockout; doubled per further failure, up to 15 minutes."""

    heartbeat_s: float = 5.0
    """How often a running worker writes its heartbeat."""
    heartbeat_timeout_s: float = 60.0
    """A running run whose heartbeat is older than this is marked lost."""
    reaper_interval_s: float = 10.0
    """How often the API looks for stale heartbeats (0 disables the reaper)."""
    metrics_flush_points: int = 500
    """The worker writes metric points at each iteration's end, or sooner when
    this many wait."""
    sse_poll_s: float = 0.5
    """How often a server-sent-events stream looks for new metrics."""
    sse_streams_per_user: int = Field(default=8, ge=1)
    """Event streams one user may have open at once (more are answered 429)."""
    trusted_token_s: float = Field(default=1.0, ge=0, le=60)
    """How long an API process trusts, for reads, a token it has checked
    (:mod:`pcail_service.trusted_tokens`): a revocation or deactivation made
    by another process or in the database holds for its reads within this
    time; writes always check. 0 checks every request in the database."""

    dataset_roots: list[Path] = Field(default_factory=list)
    """Folders that datasets registered by server path must lie in (JSON list);
    empty means the data dir. The bundled datasets' folder is always allowed."""
    max_upload_mb: float = 200.0
    """Largest dataset upload accepted (bytes received, chunked or not)."""
    max_json_kb: float = 1024.0
    """Largest body of every other route."""
    max_dataset_mb: float = 1024.0
    """Largest expanded size of a dataset file's arrays (read from its headers)."""
    allowed_envs: list[str] = Field(default_factory=lambda: list(DEFAULT_ALLOWED_ENVS))
    """Tasks runs may train on (JSON list): exact ids, ``module:*`` for every id
    a module registers, ``*`` for any; naming a module lets workers import it,
    i.e. run its code (pcail_service.env_policy). Default: the paper's seven and
    gymnasium's MuJoCo and classic-control Box tasks."""
    trackers: list[str] = Field(default_factory=list)
    """Trackers every run's metrics also go to (JSON list of ``tensorboard``,
    ``mlflow``, ``wandb``; pcail.trackers): event files and offline W&B runs
    in the run's folder, MLflow at the worker's ``MLFLOW_TRACKING_URI``."""
    max_active_runs: int = 200
    """Pending plus running runs one user may have at once (0: no cap)."""
    shutdown_grace_s: float = 30.0
    """On SIGTERM, how long workers get to finish a checkpoint before a kill."""
    bundled_datasets_dir: Path | None = None
    """Datasets registered at embedded start-up; empty means pcail's bundled ones."""
    suite_datasets: bool = True
    """Register the benchmark suites' datasets found here at start-up (the public
    files once fetched, UID's progression, cached generated sets)."""
    frontend_dir: Path | None = None
    """Built browser app served at ``/``; empty means ``frontend/dist`` if present."""
    cors_origins: list[str] = Field(default_factory=list)
    """Origins allowed to call the API from a browser (JSON list)."""
    dev_mode: bool = False
    """Let the distributed stack start with the example secrets of ``.env.example``
    (a machine nobody else can reach); off, ``api``, ``worker`` and ``setup``
    refuse them."""
    hsts_seconds: int = Field(default=31_536_000, ge=0)
    """``Strict-Transport-Security`` max-age on answers served over HTTPS (0: none)."""
    api_workers: int = Field(default=0, ge=0, le=64)
    """API processes (uvicorn workers) sharing the port; 0 means one per core.
    With more than one, each reads its settings from the environment; the
    login throttle and the stream slots are in the database they share."""
    db_pool_size: int = Field(default=5, ge=1, le=500)
    """Database connections one API process holds at most; a request that
    finds them all in use waits for one. Keep processes x this, plus the
    workers' connections, under the server's ``max_connections`` (PostgreSQL:
    100 by default)."""
    db_pool_timeout_s: float = Field(default=30.0, gt=0, le=600)
    """How long a request waits for a free connection before it is answered
    503 (the database is busy)."""
    host: str = "127.0.0.1"
    """Address the embedded server listens on."""
    port: int = 8000
    """Port the embedded server listens on."""

    @property
    def api_processes(self) -> int:
        """How many API processes to run (``api_workers``, or the core count)."""
        return self.api_workers or os.cpu_count() or 1

    @property
    def sqlalchemy_url(self) -> str:
        """The database URL, SQLite under data_dir when none is set."""
        url = self.database_url or f"sqlite:///{self.data_dir / 'pcail.sqlite'}"
        if url.startswith(("postgresql://", "postgres://")):
            url = "postgresql+psycopg://" + url.split("://", 1)[1]
        return url

    @field_validator("admin_password")
    @classmethod
    def _strong_admin_password(cls, value: SecretStr) -> SecretStr:
        if value.get_secret_value():
            from pcail_service import passwords

            try:
                passwords.check(value.get_secret_value())
            except passwords.WeakPassword as exc:
                raise ValueError(f"PCAIL_ADMIN_PASSWORD: {exc}") from exc
        return value

    @property
    def allowed_dataset_roots(self) -> list[Path]:
        """Where datasets registered by path may lie: the configured folders
        (the data dir by default) and the bundled datasets' folders."""
        package = Path(__file__).resolve().parents[1] / "pcail" / "data" / "bundled"
        roots = list(self.dataset_roots) or [self.data_dir]
        return [*roots, package, *filter(None, [self.bundled_datasets_dir])]

    @property
    def artifacts_root(self) -> Path:
        """Where local artifacts live."""
        return self.artifacts_dir or self.data_dir / "artifacts"

    @property
    def work_root(self) -> Path:
        """Where workers write run outputs before they reach the artifact store."""
        return self.work_dir or self.data_dir / "work"

    @property
    def broker_dir(self) -> Path:
        """Folder of the filesystem broker's messages."""
        return self.data_dir / "broker"


@lru_cache
def get_settings() -> Settings:
    """The process-wide settings, read once from the environment."""
    return Settings()
