"""Database tables (SQLAlchemy 2). Alembic migrations are the only way they are made.

Metrics are stored one row per ``(run, key, step)`` with the key interned in
``metric_keys``: four numbers per point, a composite primary key that serves
every read (a key's series from a step on) and nothing else, so a million
points per run stays a few tens of megabytes.
"""

from __future__ import annotations

import enum
from datetime import UTC, datetime
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    CheckConstraint,
    DateTime,
    Float,
    ForeignKey,
    Index,
    Integer,
    LargeBinary,
    MetaData,
    String,
    Text,
    UniqueConstraint,
)
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship
from sqlalchemy.types import TypeDecorator

NAMING = {
    "ix": "ix_%(column_0_label)s",
    "uq": "uq_%(table_name)s_%(column_0_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}


def utcnow() -> datetime:
    """The current time, timezone-aware UTC."""
    return datetime.now(UTC)


class UTCDateTime(TypeDecorator[datetime]):
    """A timestamp stored as naive UTC and read back timezone-aware, on any database."""

    impl = DateTime
    cache_ok = True

    def process_bind_param(
        self, value: datetime | None, dialect: Dialect
    ) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("timestamps must be timezone-aware")
        return value.astimezone(UTC).replace(tzinfo=None)

    def process_result_value(
        self, value: datetime | None, dialect: Dialect
    ) -> datetime | None:
        return None if value is None else value.replace(tzinfo=UTC)


class Base(DeclarativeBase):
    """Declarative base with deterministic constraint names (for migrations)."""

    metadata = MetaData(naming_convention=NAMING)
    type_annotation_map = {  # noqa: RUF012  (SQLAlchemy reads it as a class attribute)
        datetime: UTCDateTime,
        dict[str, Any]: JSON,
        list[Any]: JSON,
    }


class Role(enum.StrEnum):
    """What a user may do: admins manage users, labelers only label."""

    admin = "admin"
    researcher = "researcher"
    labeler = "labeler"


class RunStatus(enum.StrEnum):
    """The run lifecycle (docs/architecture.md, a run's life)."""

    pending = "pending"
    running = "running"
    succeeded = "succeeded"
    failed = "failed"
    errored = "errored"
    cancelled = "cancelled"
    lost = "lost"


TERMINAL = frozenset(
    {
        RunStatus.succeeded,
        RunStatus.failed,
        RunStatus.errored,
        RunStatus.cancelled,
        RunStatus.lost,
    }
)
"""Statuses a run never leaves by itself (retry starts a new attempt)."""


def _in(values: type[enum.StrEnum]) -> str:
    return ", ".join(f"'{v.value}'" for v in values)


class User(Base):
    """A person with a role; the password is stored as an argon2 hash only."""

    __tablename__ = "users"
    __table_args__ = (CheckConstraint(f"role IN ({_in(Role)})", name="role"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    email: Mapped[str] = mapped_column(String(255), unique=True)
    full_name: Mapped[str] = mapped_column(String(255), default="")
    password_hash: Mapped[str] = mapped_column(String(255))
    role: Mapped[str] = mapped_column(String(16))
    is_active: Mapped[bool] = mapped_column(Boolean, default=True)
    must_change_password: Mapped[bool] = mapped_column(Boolean, default=False)
    """Set for a one-time password: every route but changing it answers 403."""
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class ApiToken(Base):
    """A bearer token (login session or named script token), stored as a SHA-256."""

    __tablename__ = "api_tokens"

    id: Mapped[int] = mapped_column(primary_key=True)
    user_id: Mapped[int] = mapped_column(ForeignKey("users.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(100))
    token_hash: Mapped[str] = mapped_column(String(64), unique=True)
    prefix: Mapped[str] = mapped_column(String(16))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    expires_at: Mapped[datetime]
    revoked_at: Mapped[datetime | None]

    user: Mapped[User] = relationship()


class Dataset(Base):
    """A registered demonstration file with its statistics and content hash."""

    __tablename__ = "datasets"

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True)
    env_id: Mapped[str] = mapped_column(String(64))
    source: Mapped[str] = mapped_column(String(16))
    path: Mapped[str] = mapped_column(Text)
    artifact_key: Mapped[str | None] = mapped_column(Text)
    content_hash: Mapped[str] = mapped_column(String(64), index=True)
    n_transitions: Mapped[int]
    n_trajectories: Mapped[int]
    obs_dim: Mapped[int]
    act_dim: Mapped[int]
    structured: Mapped[bool]
    stats: Mapped[dict[str, Any]]
    provenance: Mapped[dict[str, Any]]
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Trajectory(Base):
    """One trajectory of a dataset: where it lies in the flat arrays and a summary."""

    __tablename__ = "trajectories"
    __table_args__ = (UniqueConstraint("dataset_id", "index"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    dataset_id: Mapped[int] = mapped_column(
        ForeignKey("datasets.id", ondelete="CASCADE")
    )
    index: Mapped[int]
    start: Mapped[int]
    length: Mapped[int]
    ret: Mapped[float | None] = mapped_column(Float)
    confidence_mean: Mapped[float | None] = mapped_column(Float)
    meta: Mapped[dict[str, Any]]


class LabelSet(Base):
    """A version of the labels of one dataset; frozen versions never change."""

    __tablename__ = "label_sets"
    __table_args__ = (UniqueConstraint("dataset_id", "name", "version"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    dataset_id: Mapped[int] = mapped_column(
        ForeignKey("datasets.id", ondelete="CASCADE")
    )
    name: Mapped[str] = mapped_column(String(200))
    version: Mapped[int] = mapped_column(default=1)
    parent_id: Mapped[int | None] = mapped_column(
        ForeignKey("label_sets.id", ondelete="SET NULL")
    )
    frozen: Mapped[bool] = mapped_column(Boolean, default=False)
    target_fraction: Mapped[float] = mapped_column(Float, default=0.2)
    provenance: Mapped[dict[str, Any]] = mapped_column(default=dict)
    """Where the labels came from: a frozen campaign's rule and labelers, an
    imported file's format ({} for hand-made sets)."""
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class LabelSegment(Base):
    """Steps ``[t0, t1)`` of a trajectory labeled ``label`` (1 optimal, 0 not).

    Segments are never updated in place: an edit closes the old row
    (``superseded_at``) and adds a new one pointing back at it, so the history
    of who labeled what and when stays.
    """

    __tablename__ = "label_segments"
    __table_args__ = (
        CheckConstraint("t1 > t0", name="span"),
        CheckConstraint("label >= 0 AND label <= 1", name="label"),
        Index("ix_label_segments_current", "label_set_id", "superseded_at"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    label_set_id: Mapped[int] = mapped_column(
        ForeignKey("label_sets.id", ondelete="CASCADE")
    )
    trajectory: Mapped[int]
    t0: Mapped[int]
    t1: Mapped[int]
    label: Mapped[float] = mapped_column(Float)
    replaces_id: Mapped[int | None] = mapped_column(
        ForeignKey("label_segments.id", ondelete="SET NULL")
    )
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    superseded_at: Mapped[datetime | None]
    superseded_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )

    creator: Mapped[User | None] = relationship(
        foreign_keys=[created_by_id], lazy="joined"
    )

    @property
    def author(self) -> str | None:
        """The e-mail of the user who made this row (None once they are deleted)."""
        return self.creator.email if self.creator else None


class CampaignRule(enum.StrEnum):
    """How the answers to an overlapped item resolve (``pcail.data.agreement``)."""

    majority = "majority"
    unanimous = "unanimous"


class Campaign(Base):
    """A labeling campaign: items of a dataset assigned to labelers, with overlap.

    Frozen, it made the label set ``label_set_id`` and takes no more answers.
    """

    __tablename__ = "label_campaigns"
    __table_args__ = (
        UniqueConstraint("dataset_id", "name"),
        CheckConstraint(f"rule IN ({_in(CampaignRule)})", name="rule"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    dataset_id: Mapped[int] = mapped_column(
        ForeignKey("datasets.id", ondelete="CASCADE")
    )
    name: Mapped[str] = mapped_column(String(200))
    fraction: Mapped[float] = mapped_column(Float)
    segment_length: Mapped[int]
    overlap: Mapped[float] = mapped_column(Float)
    raters: Mapped[int]
    """Labelers per overlapped item."""
    rule: Mapped[str] = mapped_column(String(16))
    use_suggestion: Mapped[bool] = mapped_column(Boolean, default=True)
    seed: Mapped[int] = mapped_column(default=0)
    frozen_at: Mapped[datetime | None]
    label_set_id: Mapped[int | None] = mapped_column(
        ForeignKey("label_sets.id", ondelete="SET NULL")
    )
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class CampaignItem(Base):
    """One segment ``[t0, t1)`` of a campaign; gold items carry ground truth."""

    __tablename__ = "campaign_items"
    __table_args__ = (
        CheckConstraint("t1 > t0", name="span"),
        Index("ix_campaign_items_campaign", "campaign_id", "position"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    campaign_id: Mapped[int] = mapped_column(
        ForeignKey("label_campaigns.id", ondelete="CASCADE")
    )
    position: Mapped[int]
    """Queue order without the suggestion (a seeded shuffle)."""
    trajectory: Mapped[int]
    t0: Mapped[int]
    t1: Mapped[int]
    gold: Mapped[float | None] = mapped_column(Float)
    """Ground-truth label of a hidden gold item; never sent to labelers."""
    resolution: Mapped[float | None] = mapped_column(Float)
    """A reviewer's decision, which overrides the rule."""
    resolved_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    resolved_at: Mapped[datetime | None]


class CampaignAnswer(Base):
    """An assignment of an item to a labeler, and their answer once given."""

    __tablename__ = "campaign_answers"
    __table_args__ = (
        UniqueConstraint("item_id", "labeler"),
        CheckConstraint("label IS NULL OR label IN (0, 1)", name="label"),
        Index("ix_campaign_answers_user", "user_id", "label"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    item_id: Mapped[int] = mapped_column(
        ForeignKey("campaign_items.id", ondelete="CASCADE")
    )
    user_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    labeler: Mapped[str] = mapped_column(String(255))
    """The labeler's e-mail (or an imported file's name for them)."""
    label: Mapped[float | None] = mapped_column(Float)
    answered_at: Mapped[datetime | None]


class Sweep(Base):
    """A grid over algorithms x environments x seeds; its runs point back at it."""

    __tablename__ = "sweeps"

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(200))
    base_config: Mapped[dict[str, Any]]
    grid: Mapped[dict[str, Any]]
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Run(Base):
    """One training run: its config, where it is in its lifecycle, its result."""

    __tablename__ = "runs"
    __table_args__ = (
        CheckConstraint(f"status IN ({_in(RunStatus)})", name="status"),
        Index("ix_runs_status_created", "status", "created_at"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(200), default="")
    algo: Mapped[str] = mapped_column(String(32), index=True)
    env_id: Mapped[str] = mapped_column(String(64), index=True)
    config: Mapped[dict[str, Any]]
    status: Mapped[str] = mapped_column(String(16), default=RunStatus.pending.value)
    dataset_id: Mapped[int | None] = mapped_column(
        ForeignKey("datasets.id", ondelete="SET NULL")
    )
    label_set_id: Mapped[int | None] = mapped_column(
        ForeignKey("label_sets.id", ondelete="SET NULL")
    )
    sweep_id: Mapped[int | None] = mapped_column(
        ForeignKey("sweeps.id", ondelete="SET NULL"), index=True
    )
    parent_id: Mapped[int | None] = mapped_column(
        ForeignKey("runs.id", ondelete="SET NULL")
    )
    created_by_id: Mapped[int | None] = mapped_column(
        ForeignKey("users.id", ondelete="SET NULL")
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    queued_at: Mapped[datetime | None]
    started_at: Mapped[datetime | None]
    finished_at: Mapped[datetime | None]
    heartbeat_at: Mapped[datetime | None]
    worker: Mapped[str | None] = mapped_column(String(255))
    attempt: Mapped[int] = mapped_column(default=1)
    resume: Mapped[bool] = mapped_column(Boolean, default=False)
    cancel_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    progress_done: Mapped[int] = mapped_column(default=0)
    """Work done so far, in the unit of ``progress_total``; the worker writes it."""
    progress_total: Mapped[int] = mapped_column(default=0)
    """The work a finished run has done: environment steps, or for BC gradient
    steps (``TrainConfig.progress_total``); written once, when the run is
    created."""
    error: Mapped[str | None] = mapped_column(Text)
    traceback: Mapped[str | None] = mapped_column(Text)
    score: Mapped[float | None] = mapped_column(Float)
    iterations: Mapped[int | None]
    timesteps: Mapped[int | None]
    out_prefix: Mapped[str | None] = mapped_column(Text)
    notes: Mapped[str] = mapped_column(Text, default="", server_default="")
    """A researcher's free-text note on the run (``PUT /runs/{id}/notes``)."""

    tags: Mapped[list[RunTag]] = relationship(
        cascade="all, delete-orphan", lazy="selectin", order_by="RunTag.tag"
    )


class RunTag(Base):
    """One tag of a run (a table, so that runs filter by tag on any database)."""

    __tablename__ = "run_tags"

    run_id: Mapped[int] = mapped_column(
        ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True
    )
    tag: Mapped[str] = mapped_column(String(100), primary_key=True, index=True)


class MetricKey(Base):
    """An interned metric name (``eval/return_mean``...)."""

    __tablename__ = "metric_keys"

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True)


class Metric(Base):
    """One point of one metric series of a run."""

    __tablename__ = "metrics"
    __table_args__ = ({"sqlite_with_rowid": False},)

    run_id: Mapped[int] = mapped_column(
        ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True
    )
    key_id: Mapped[int] = mapped_column(Integer, primary_key=True)
    """A ``metric_keys.id``; no foreign key: keys are never deleted, and the
    per-row check would cost a third of the ingestion rate."""
    step: Mapped[int] = mapped_column(Integer, primary_key=True)
    value: Mapped[float] = mapped_column(Float)


class RunMetricKey(Base):
    """Which keys a run has points for (so listing them never scans its points)."""

    __tablename__ = "run_metric_keys"

    run_id: Mapped[int] = mapped_column(
        ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True
    )
    key_id: Mapped[int] = mapped_column(
        ForeignKey("metric_keys.id", ondelete="CASCADE"), primary_key=True
    )


class SeriesAnswer(Base):
    """A finished run's encoded answer to one series query, kept for every API
    process (:mod:`pcail_service.series_cache`)."""

    __tablename__ = "series_answers"

    run_id: Mapped[int] = mapped_column(
        ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True
    )
    query: Mapped[str] = mapped_column(String(64), primary_key=True)
    """A hash of the query (keys, ``since``, ``points``)."""
    version: Mapped[str] = mapped_column(String(64))
    """The run's attempt and finish time when answered: another is stale."""
    body: Mapped[bytes] = mapped_column(LargeBinary)


class Rollout(Base):
    """A recorded evaluation episode of a run; the recording is an artifact."""

    __tablename__ = "rollouts"

    id: Mapped[int] = mapped_column(primary_key=True)
    run_id: Mapped[int] = mapped_column(
        ForeignKey("runs.id", ondelete="CASCADE"), index=True
    )
    step: Mapped[int]
    episode: Mapped[int] = mapped_column(default=0)
    ret: Mapped[float | None] = mapped_column(Float)
    length: Mapped[int | None]
    artifact_key: Mapped[str] = mapped_column(Text)
    info: Mapped[dict[str, Any]]
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Worker(Base):
    """A worker process that is or was alive, with its own heartbeat."""

    __tablename__ = "workers"

    hostname: Mapped[str] = mapped_column(String(255), primary_key=True)
    started_at: Mapped[datetime] = mapped_column(default=utcnow)
    heartbeat_at: Mapped[datetime] = mapped_column(default=utcnow)
    run_id: Mapped[int | None] = mapped_column(
        ForeignKey("runs.id", ondelete="SET NULL")
    )


class DriveOutcome(enum.StrEnum):
    """How a driven episode ended; ``truncated``: stopped, disconnected or shut down."""

    success = "success"
    collision = "collision"
    timeout = "timeout"
    truncated = "truncated"


class DriveSession(Base):
    """An operator's sitting on the Drive page: one connection, many episodes."""

    __tablename__ = "drive_sessions"

    id: Mapped[int] = mapped_column(primary_key=True)
    user_id: Mapped[int] = mapped_column(ForeignKey("users.id", ondelete="CASCADE"))
    dataset_id: Mapped[int] = mapped_column(
        ForeignKey("datasets.id", ondelete="CASCADE")
    )
    env_id: Mapped[str] = mapped_column(String(64))
    layout_seed: Mapped[int | None]
    time_scale: Mapped[float] = mapped_column(Float, default=1.0)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    connected_at: Mapped[datetime | None]
    ended_at: Mapped[datetime | None]


class DriveEpisode(Base):
    """One driven episode, its outcome and task metrics, and its trajectory's index.

    ``trajectory`` is the index in the dataset (None only for an episode that
    ended before its first step: there is nothing to store).
    """

    __tablename__ = "drive_episodes"
    __table_args__ = (
        UniqueConstraint("session_id", "index"),
        CheckConstraint(f"outcome IN ({_in(DriveOutcome)})", name="outcome"),
        Index("ix_drive_episodes_user", "user_id", "id"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    session_id: Mapped[int] = mapped_column(
        ForeignKey("drive_sessions.id", ondelete="CASCADE")
    )
    user_id: Mapped[int] = mapped_column(ForeignKey("users.id", ondelete="CASCADE"))
    dataset_id: Mapped[int] = mapped_column(
        ForeignKey("datasets.id", ondelete="CASCADE")
    )
    index: Mapped[int]
    trajectory: Mapped[int | None]
    outcome: Mapped[str] = mapped_column(String(16))
    steps: Mapped[int]
    ret: Mapped[float] = mapped_column(Float)
    success: Mapped[bool] = mapped_column(Boolean)
    collision: Mapped[bool] = mapped_column(Boolean)
    path_length: Mapped[float] = mapped_column(Float)
    straight_line_distance: Mapped[float] = mapped_column(Float)
    path_efficiency: Mapped[float | None] = mapped_column(Float)
    min_clearance: Mapped[float] = mapped_column(Float)
    started_at: Mapped[datetime]
    ended_at: Mapped[datetime] = mapped_column(default=utcnow)


class LoginFailure(Base):
    """One wrong sign-in of a key (``account:<email>``, ``client:<address>``),
    shared by every API process (pcail_service.ratelimit)."""

    __tablename__ = "login_failures"
    __table_args__ = (
        Index("ix_login_failures_key_at", "key", "at"),
        Index("ix_login_failures_at", "at"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    key: Mapped[str] = mapped_column(String(300))
    at: Mapped[float] = mapped_column(Float)
    """Unix time of the failure."""


class Lease(Base):
    """A slot held until ``expires_at`` (Unix time) unless renewed: an open event
    stream of a user, a sign-in being checked for an address (pcail_service.leases)."""

    __tablename__ = "leases"
    __table_args__ = (Index("ix_leases_owner", "kind", "owner", "expires_at"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    kind: Mapped[str] = mapped_column(String(16))
    owner: Mapped[str] = mapped_column(String(300))
    expires_at: Mapped[float] = mapped_column(Float)
