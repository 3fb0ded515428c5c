"""Data access: the queries the routers run, one function each.

Routers call these instead of building ``select()`` statements; each takes
the request's session and returns rows (or ``None``), never an HTTP answer,
so the same query serves the routes, the event streams and the middleware.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any, Literal

from sqlalchemy import delete, func, select, update
from sqlalchemy.orm import Session

from pcail_service.models import (
    ApiToken,
    Dataset,
    DriveEpisode,
    LabelSegment,
    LabelSet,
    Metric,
    MetricKey,
    Rollout,
    Run,
    RunStatus,
    RunTag,
    Sweep,
    Trajectory,
    User,
    Worker,
)
from pcail_service.schemas.runs import RunSummary
from pcail_service.security import token_hash

# -- users -------------------------------------------------------------------


def lookup_user(session: Session, token: str | None) -> User | None:
    """The active user of an unexpired, unrevoked token, or None."""
    checked = checked_token(session, token)
    return None if checked is None else checked[0]


def checked_token(session: Session, token: str | None) -> tuple[User, datetime] | None:
    """The active user of an unexpired, unrevoked token and when the token
    expires, or None (one query: the user with the token's columns)."""
    if not token or len(token) > 200:
        return None
    row = session.execute(
        select(User, ApiToken.expires_at, ApiToken.revoked_at)
        .join(ApiToken, ApiToken.user_id == User.id)
        .where(ApiToken.token_hash == token_hash(token))
    ).first()
    if row is None:
        return None
    user, expires_at, revoked_at = row
    if revoked_at is not None or expires_at <= datetime.now(UTC) or not user.is_active:
        return None
    return user, expires_at


def users(session: Session, offset: int, limit: int) -> tuple[list[User], int]:
    """One page of users in the order they were made, and how many there are."""
    rows = session.scalars(select(User).order_by(User.id).offset(offset).limit(limit))
    return list(rows), session.scalar(select(func.count()).select_from(User)) or 0


def user_with_email(session: Session, email: str) -> User | None:
    """The user whose lower-cased email is ``email``, or None."""
    return session.scalar(select(User).where(func.lower(User.email) == email))


# -- workers -----------------------------------------------------------------


def workers(session: Session) -> list[Worker]:
    """Every registered worker, by host name."""
    return list(session.scalars(select(Worker).order_by(Worker.hostname)))


# -- runs --------------------------------------------------------------------

RUN_SORT_COLUMNS = {
    "id": Run.id,
    "name": Run.name,
    "status": Run.status,
    "algo": Run.algo,
    "env_id": Run.env_id,
    "score": Run.score,
    "created_at": Run.created_at,
    "started_at": Run.started_at,
    "finished_at": Run.finished_at,
    "progress": Run.progress_done,
}
"""Columns a run listing may be sorted by (ties broken by id)."""
_SUMMARY_COLUMNS = [
    getattr(Run, name)
    for name in RunSummary.model_fields
    if name not in ("seed", "tags")
]


@dataclass(frozen=True)
class RunFilter:
    """Which runs a listing keeps (every field left empty keeps all)."""

    statuses: Sequence[str] = ()
    algo: str | None = None
    env_id: str | None = None
    sweep_id: int | None = None
    tags: Sequence[str] = ()
    """Parts of tags: the run has a tag containing each (case-insensitive)."""
    name_part: str | None = None
    ids: Sequence[int] = ()

    def where(self) -> list[Any]:
        """The filter as SQL conditions."""
        where: list[Any] = []
        if self.statuses:
            where.append(Run.status.in_(self.statuses))
        if self.algo:
            where.append(Run.algo == self.algo)
        if self.env_id:
            where.append(Run.env_id == self.env_id)
        if self.sweep_id is not None:
            where.append(Run.sweep_id == self.sweep_id)
        for part in (t.strip() for t in self.tags):
            if part:
                matching = func.lower(RunTag.tag).contains(
                    part.lower(), autoescape=True
                )
                where.append(Run.id.in_(select(RunTag.run_id).where(matching)))
        if self.name_part:
            where.append(Run.name.contains(self.name_part, autoescape=True))
        if self.ids:
            where.append(Run.id.in_(self.ids))
        return where


def run_summaries(
    session: Session,
    keep: RunFilter,
    sort: str,
    order: Literal["asc", "desc"],
    offset: int,
    limit: int,
) -> tuple[list[dict[str, Any]], int]:
    """One page of run summaries (as ``RunSummary`` fields, tags in name order)
    and how many runs the filter keeps. Runs without a value of the sort
    column come last in either order."""
    where = keep.where()
    column = RUN_SORT_COLUMNS[sort]
    direction = column.asc() if order == "asc" else column.desc()
    tie = Run.id.asc() if order == "asc" else Run.id.desc()
    rows = session.execute(
        select(*_SUMMARY_COLUMNS, Run.config["seed"].as_integer().label("seed"))
        .where(*where)
        .order_by(column.is_(None), direction, tie)
        .offset(offset)
        .limit(limit)
    ).mappings()
    data = [dict(r, tags=[]) for r in rows]
    by_id = {r["id"]: r for r in data}
    if by_id:
        tags = select(RunTag.run_id, RunTag.tag).where(RunTag.run_id.in_(by_id))
        for run_id, name in session.execute(tags.order_by(RunTag.tag)):
            by_id[run_id]["tags"].append(name)
    count = session.scalar(select(func.count()).select_from(Run).where(*where))
    return data, count or 0


def run_metric_points(session: Session, run_id: int) -> list[tuple[int, str, float]]:
    """Every metric point of a run as ``(step, key, value)``, by step."""
    rows = session.execute(
        select(Metric.step, MetricKey.name, Metric.value)
        .join(MetricKey, MetricKey.id == Metric.key_id)
        .where(Metric.run_id == run_id)
        .order_by(Metric.step)
    )
    return [(step, key, value) for step, key, value in rows]


def finished_run_timings(
    session: Session, algo: str, min_steps: int, limit: int
) -> list[tuple[str, int, datetime, datetime]]:
    """``(env_id, timesteps, started_at, finished_at)`` of the newest ``limit``
    succeeded runs of ``algo`` with at least ``min_steps`` timesteps."""
    rows = session.execute(
        select(Run.env_id, Run.progress_done, Run.started_at, Run.finished_at)
        .where(Run.status == RunStatus.succeeded.value)
        .where(Run.algo == algo)
        .where(Run.progress_done >= min_steps)
        .where(Run.started_at.is_not(None), Run.finished_at.is_not(None))
        .order_by(Run.id.desc())
        .limit(limit)
    )
    return [
        (env_id, steps, start, end)
        for env_id, steps, start, end in rows
        if start is not None and end is not None  # as the query keeps: for mypy
    ]


# -- sweeps ------------------------------------------------------------------


def sweeps(session: Session, offset: int, limit: int) -> tuple[list[Sweep], int]:
    """One page of sweeps, newest first, and how many there are."""
    rows = session.scalars(
        select(Sweep).order_by(Sweep.id.desc()).offset(offset).limit(limit)
    )
    return list(rows), session.scalar(select(func.count()).select_from(Sweep)) or 0


def sweep_run_statuses(session: Session, sweep_id: int) -> list[tuple[int, str]]:
    """``(run id, status)`` of every run of a sweep, by id."""
    rows = session.execute(
        select(Run.id, Run.status).where(Run.sweep_id == sweep_id).order_by(Run.id)
    )
    return [(run_id, state) for run_id, state in rows]


# -- rollouts ----------------------------------------------------------------


def run_rollouts(session: Session, run_id: int) -> list[Rollout]:
    """A run's recorded evaluation episodes, oldest first."""
    stmt = select(Rollout).where(Rollout.run_id == run_id).order_by(Rollout.id)
    return list(session.scalars(stmt))


def latest_rollout(session: Session, run_id: int) -> Rollout | None:
    """A run's newest recorded evaluation episode, or None."""
    return session.scalar(
        select(Rollout)
        .where(Rollout.run_id == run_id)
        .order_by(Rollout.id.desc())
        .limit(1)
    )


def run_rollout(session: Session, run_id: int, rollout_id: int) -> Rollout | None:
    """Rollout ``rollout_id`` if it is one of run ``run_id``'s, else None."""
    rollout = session.get(Rollout, rollout_id)
    return rollout if rollout is not None and rollout.run_id == run_id else None


# -- datasets ----------------------------------------------------------------


def dataset_ids(session: Session) -> dict[str, int]:
    """The id of every dataset, by name."""
    rows = session.execute(select(Dataset.name, Dataset.id))
    return {name: id_ for name, id_ in rows}


def dataset_named(session: Session, name: str) -> int | None:
    """The id of the dataset called ``name``, or None."""
    return session.scalar(select(Dataset.id).where(Dataset.name == name))


def datasets(
    session: Session, env_id: str | None, offset: int, limit: int
) -> tuple[list[Dataset], int]:
    """One page of datasets, newest first (of one task when ``env_id``), and
    how many there are."""
    where = [Dataset.env_id == env_id] if env_id else []
    rows = session.scalars(
        select(Dataset)
        .where(*where)
        .order_by(Dataset.id.desc())
        .offset(offset)
        .limit(limit)
    )
    count = session.scalar(select(func.count()).select_from(Dataset).where(*where))
    return list(rows), count or 0


def trajectories(
    session: Session, dataset_id: int, offset: int, limit: int
) -> list[Trajectory]:
    """One page of a dataset's trajectory index, in order."""
    return list(
        session.scalars(
            select(Trajectory)
            .where(Trajectory.dataset_id == dataset_id)
            .order_by(Trajectory.index)
            .offset(offset)
            .limit(limit)
        )
    )


def trajectory_lengths(session: Session, dataset_id: int) -> dict[int, int]:
    """The length of each trajectory of a dataset, by index."""
    stmt = select(Trajectory.index, Trajectory.length)
    rows = session.execute(stmt.where(Trajectory.dataset_id == dataset_id))
    return {index: length for index, length in rows}


def trajectory(session: Session, dataset_id: int, index: int) -> Trajectory | None:
    """Trajectory ``index`` of a dataset, or None."""
    return session.scalar(
        select(Trajectory).where(
            Trajectory.dataset_id == dataset_id, Trajectory.index == index
        )
    )


def runs_using_dataset(session: Session, dataset_id: int, limit: int) -> list[int]:
    """The ids of the first ``limit`` runs that train or trained on a dataset."""
    stmt = select(Run.id).where(Run.dataset_id == dataset_id)
    return list(session.scalars(stmt.order_by(Run.id).limit(limit)))


def datasets_with_file(session: Session, artifact_key: str) -> int:
    """How many datasets keep their file under ``artifact_key``."""
    stmt = select(func.count()).select_from(Dataset)
    return session.scalar(stmt.where(Dataset.artifact_key == artifact_key)) or 0


def episode_driver(session: Session, dataset_id: int, index: int) -> int | None:
    """The id of the user who drove trajectory ``index`` of a dataset, or None."""
    return session.scalar(
        select(DriveEpisode.user_id).where(
            DriveEpisode.dataset_id == dataset_id, DriveEpisode.trajectory == index
        )
    )


def replace_dataset_version(
    session: Session, row: Dataset, values: dict[str, Any]
) -> bool:
    """Set ``values`` on a dataset unless its content changed since ``row`` was
    read; whether it was set (not committed)."""
    done = session.execute(
        update(Dataset)
        .where(Dataset.id == row.id, Dataset.content_hash == row.content_hash)
        .values(**values)
    )
    return done.rowcount == 1  # type: ignore[attr-defined]


def delete_recorded_trajectory(session: Session, dataset_id: int, index: int) -> None:
    """Drop trajectory ``index`` of a dataset from its index and its driven
    episodes (not committed)."""
    session.execute(
        delete(Trajectory).where(
            Trajectory.dataset_id == dataset_id, Trajectory.index == index
        )
    )
    session.execute(
        delete(DriveEpisode).where(
            DriveEpisode.dataset_id == dataset_id, DriveEpisode.trajectory == index
        )
    )


# -- labels ------------------------------------------------------------------


def label_set_named(session: Session, dataset_id: int, name: str) -> LabelSet | None:
    """The label set of a dataset called ``name``, or None."""
    return session.scalars(
        select(LabelSet).where(LabelSet.dataset_id == dataset_id, LabelSet.name == name)
    ).first()


def label_sets(session: Session, dataset_id: int | None) -> list[LabelSet]:
    """Label-set versions by name and version (of one dataset when given)."""
    where = [LabelSet.dataset_id == dataset_id] if dataset_id is not None else []
    stmt = select(LabelSet).where(*where).order_by(LabelSet.name, LabelSet.version)
    return list(session.scalars(stmt))


def labeled_segments(session: Session, dataset_id: int, trajectory: int) -> int:
    """How many segments of trajectory ``trajectory`` the dataset's label sets
    hold."""
    return (
        session.scalar(
            select(func.count())
            .select_from(LabelSegment)
            .join(LabelSet, LabelSet.id == LabelSegment.label_set_id)
            .where(
                LabelSet.dataset_id == dataset_id,
                LabelSegment.trajectory == trajectory,
            )
        )
        or 0
    )


def segment_history(session: Session, label_set_id: int) -> list[LabelSegment]:
    """Every segment of a label set, superseded ones included, oldest first."""
    stmt = (
        select(LabelSegment)
        .where(LabelSegment.label_set_id == label_set_id)
        .order_by(LabelSegment.id)
    )
    return list(session.scalars(stmt))
