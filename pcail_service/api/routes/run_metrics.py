"""A run's metrics: its keys, its series (bucketed when long) and the
phase-aware schedule trace."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Request, Response
from sqlalchemy.orm import Session

from pcail_service import metrics
from pcail_service.deps import (
    Id,
    Labeler,
    SeriesCacheDep,
    SessionDep,
    check_run_exists,
    run_or_404,
)
from pcail_service.etags import etagged
from pcail_service.models import Run
from pcail_service.schemas.runs import RunMetrics
from pcail_service.series_cache import SeriesCache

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
def metric_keys(_: Labeler, run_id: Id, session: SessionDep) -> list[str]:
    """Every metric key the run has points for."""
    check_run_exists(session, run_id)
    return metrics.run_keys(session, run_id)


@router.get("/{run_id}/metrics", response_model=RunMetrics)
def get_metrics(
    run_id: Id,
    request: Request,
    session: SessionDep,
    cache: SeriesCacheDep,
    _: Labeler,
    keys: Annotated[list[str] | None, Query(max_length=100)] = None,
    since: Since = None,
    points: Points = None,
    max_points: MaxPoints = None,
) -> Response:
    """Series by key (``prefix/*`` for groups; all when none), after ``since``.

    With an ``ETag`` (304 when unchanged); a finished run's answers are
    remembered by every API process (:mod:`pcail_service.series_cache`).
    """
    run = run_or_404(session, run_id, tags=False)
    limit = points or max_points or 2000
    return _series(request, session, cache, run, keys or [], since, limit)


@router.get("/{run_id}/alpha", response_model=RunMetrics)
def alpha_trace(
    run_id: Id,
    request: Request,
    session: SessionDep,
    cache: SeriesCacheDep,
    _: Labeler,
    since: Since = None,
    points: Points = None,
    max_points: MaxPoints = None,
) -> Response:
    """The phase-aware schedule trace: every ``schedule/*`` series (with an
    ``ETag``, remembered for a finished run like ``/metrics``)."""
    run = run_or_404(session, run_id, tags=False)
    limit = points or max_points or 2000
    return _series(request, session, cache, run, ["schedule/*"], since, limit)


def _series(
    request: Request,
    session: Session,
    cache: SeriesCache,
    run: Run,
    patterns: list[str],
    since: int | None,
    max_points: int,
) -> Response:
    def encode() -> bytes:
        names = metrics.resolve_keys(session, run.id, patterns)
        series = metrics.read_series(session, run.id, names, since, max_points)
        steps = [s.steps[-1] for s in series if s.steps]
        last = max(steps, default=since)
        answer = RunMetrics(run_id=run.id, series=series, last_step=last)
        return answer.model_dump_json().encode()

    query = (tuple(patterns), since, max_points)
    return etagged(request, cache.answer(run, query, encode, session))
