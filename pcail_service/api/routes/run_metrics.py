"""A run's metrics: its keys, its series (bucketed when long) and the
phase-aware schedule trace."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from sqlalchemy.orm import Session

from pcail_service import metrics
from pcail_service.deps import Id, Labeler, RunDep, SessionDep, run_or_404
from pcail_service.schemas.runs import RunMetrics

router = APIRouter(prefix="/runs", tags=["runs"])
Points = Annotated[
    int | None,
    Query(
        ge=2,
        le=100_000,
        description="At most this many points per series (default 2000): a longer "
        "series comes back in equal step buckets, each with its last step, mean, "
        "minimum and maximum (``mins``, ``maxs``), so peaks survive.",
    ),
]
MaxPoints = Annotated[
    int | None,
    Query(ge=2, le=100_000, deprecated=True, description="Old name of ``points``."),
]
Since = Annotated[
    int | None, Query(ge=-1, le=2**62, description="Only points after this step.")
]


@router.get("/{run_id}/metrics/keys", response_model=list[str])
def metric_keys(_: Labeler, run: RunDep, session: SessionDep) -> list[str]:
    """Every metric key the run has points for."""
    return metrics.run_keys(session, run.id)


@router.get("/{run_id}/metrics", response_model=RunMetrics)
def get_metrics(
    run_id: Id,
    session: SessionDep,
    _: Labeler,
    keys: Annotated[list[str] | None, Query(max_length=100)] = None,
    since: Since = None,
    points: Points = None,
    max_points: MaxPoints = None,
) -> RunMetrics:
    """Series by key (``prefix/*`` for groups; all when none), after ``since``."""
    run = run_or_404(session, run_id)
    return _series(session, run.id, keys or [], since, points or max_points or 2000)


@router.get("/{run_id}/alpha", response_model=RunMetrics)
def alpha_trace(
    run_id: Id,
    session: SessionDep,
    _: Labeler,
    since: Since = None,
    points: Points = None,
    max_points: MaxPoints = None,
) -> RunMetrics:
    """The phase-aware schedule trace: every ``schedule/*`` series."""
    run = run_or_404(session, run_id)
    points = points or max_points or 2000
    return _series(session, run.id, ["schedule/*"], since, points)


def _series(
    session: Session,
    run_id: int,
    patterns: list[str],
    since: int | None,
    max_points: int,
) -> RunMetrics:
    names = metrics.resolve_keys(session, run_id, patterns)
    series = metrics.read_series(session, run_id, names, since, max_points)
    steps = [s.steps[-1] for s in series if s.steps]
    return RunMetrics(run_id=run_id, series=series, last_step=max(steps, default=since))
