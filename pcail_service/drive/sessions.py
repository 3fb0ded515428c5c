"""Drive sessions in the database: open, store episodes, close, summarise."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from pcail.envs.usv.metrics import usv_metrics
from pcail_service import models
from pcail_service.artifacts import ArtifactStore
from pcail_service.drive import recording_datasets
from pcail_service.drive.connection import Ended, SessionSpec
from pcail_service.models import DriveOutcome, utcnow


class SessionRefused(Exception):
    """A websocket that may not drive this session (an HTTP status and why)."""

    def __init__(self, status: int, detail: str) -> None:
        super().__init__(detail)
        self.status = status


def claim(session: Session, session_id: int, user: models.User) -> SessionSpec:
    """Mark a session connected (once only) and return what it records.

    Raises:
        SessionRefused: 404 unknown, 403 someone else's, 409 already driven.
    """
    row = session.get(models.DriveSession, session_id)
    if row is None:
        raise SessionRefused(404, f"no drive session {session_id}")
    if row.user_id != user.id:
        raise SessionRefused(403, f"drive session {session_id} is another user's")
    claimed = session.execute(
        update(models.DriveSession)
        .where(
            models.DriveSession.id == session_id,
            models.DriveSession.connected_at.is_(None),
        )
        .values(connected_at=utcnow())
    )
    if claimed.rowcount != 1:  # type: ignore[attr-defined]
        session.rollback()
        raise SessionRefused(
            409, f"drive session {session_id} was already driven; start a new one"
        )
    session.commit()
    return SessionSpec(
        session_id=row.id,
        user_id=user.id,
        operator=user.email,
        dataset_id=row.dataset_id,
        layout_seed=row.layout_seed,
        time_scale=row.time_scale,
    )


def close(session: Session, session_id: int) -> None:
    """Mark the session ended."""
    session.execute(
        update(models.DriveSession)
        .where(models.DriveSession.id == session_id)
        .values(ended_at=utcnow())
    )
    session.commit()


def trajectory_meta(ended: Ended) -> dict[str, Any]:
    """The ``traj_meta`` entry of a driven episode (what the labeling page shows)."""
    spec, record = ended.spec, ended.record
    summary = {k: v for k, v in record.summary.items() if k not in ("steps",)}
    return {
        "source": "drive",
        "operator": spec.operator,
        "operator_id": spec.user_id,
        "session": spec.session_id,
        "episode": ended.index,
        "outcome": record.outcome.value,
        "end_reason": ended.end_reason,
        **summary,
        "layout_seed": spec.layout_seed,
        "time_scale": spec.time_scale,
        "devices": list(ended.devices),
        "started_at": record.started_at.isoformat(timespec="seconds"),
        "ended_at": record.ended_at.isoformat(timespec="seconds"),
    }


def store_episode(
    session: Session, store: ArtifactStore, cache_dir: Path, ended: Ended
) -> int | None:
    """Store the episode's row and, when it has steps, its trajectory (committed).

    Returns:
        The trajectory's index in the dataset, None for an episode of no steps.
    """
    record, summary = ended.record, ended.record.summary
    row = models.DriveEpisode(
        session_id=ended.spec.session_id,
        user_id=ended.spec.user_id,
        dataset_id=ended.spec.dataset_id,
        index=ended.index,
        outcome=record.outcome.value,
        steps=record.steps,
        ret=summary["return"],
        success=summary["success"],
        collision=summary["collision"],
        path_length=summary["path_length"],
        straight_line_distance=summary["straight_line_distance"],
        path_efficiency=summary["path_efficiency"],
        min_clearance=summary["min_clearance"],
        started_at=record.started_at,
        ended_at=record.ended_at,
    )
    if record.steps == 0:
        session.add(row)
        session.commit()
        return None
    return recording_datasets.append_episode(
        session,
        store,
        cache_dir,
        dataset_id=ended.spec.dataset_id,
        meta=trajectory_meta(ended),
        episode=record,
        episode_row=row,
    )


def practice(
    session: Session, user_id: int, env_id: str | None
) -> list[models.DriveEpisode]:
    """An operator's driven episodes, oldest first, optionally of one task."""
    query = select(models.DriveEpisode).where(models.DriveEpisode.user_id == user_id)
    if env_id is not None:
        query = query.join(
            models.DriveSession,
            models.DriveSession.id == models.DriveEpisode.session_id,
        ).where(models.DriveSession.env_id == env_id)
    return list(session.scalars(query.order_by(models.DriveEpisode.id)))


def practice_rates(episodes: Sequence[models.DriveEpisode]) -> dict[str, Any]:
    """Task metrics over the finished (not truncated) episodes; None when none."""
    finished = [e for e in episodes if e.outcome != DriveOutcome.truncated.value]
    if not finished:
        return {
            "finished": 0,
            "success_rate": None,
            "path_efficiency": None,
            "safety_rate": None,
        }
    rates = usv_metrics(
        {
            "success": e.success,
            "collision": e.collision,
            "path_length": e.path_length,
            "straight_line_distance": e.straight_line_distance,
        }
        for e in finished
    )
    efficiency = rates["path_efficiency"]
    return {
        "finished": len(finished),
        "success_rate": rates["success_rate"],
        "path_efficiency": None if math.isnan(efficiency) else efficiency,
        "safety_rate": rates["safety_rate"],
    }
