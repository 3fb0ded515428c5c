"""Runs: launch, list, inspect, cancel, retry, clone, delete.

A run's metrics are in :mod:`~pcail_service.api.routes.run_metrics`, what it
wrote (rollouts, their recordings, its log) in
:mod:`~pcail_service.api.routes.run_outputs`, its event stream in
:mod:`~pcail_service.api.routes.run_events`, and its downloads and note in
:mod:`~pcail_service.api.routes.run_files`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, HTTPException, Query, Request, Response, status
from pydantic import Field, TypeAdapter

from pcail_service import blind, crud
from pcail_service import runs as service
from pcail_service.deps import (
    ArtifactsDep,
    Id,
    Labeler,
    Limit,
    Offset,
    OwnedRunDep,
    QueryId,
    QueueDep,
    Researcher,
    SessionDep,
    SettingsDep,
    run_or_404,
)
from pcail_service.etags import etagged, etagged_model
from pcail_service.models import TERMINAL, Run, RunStatus
from pcail_service.schemas.common import Page
from pcail_service.schemas.runs import RunClone, RunCreate, RunPublic, RunSummary

router = APIRouter(prefix="/runs", tags=["runs"])


def _conflict(exc: service.Conflict) -> HTTPException:
    return HTTPException(status.HTTP_409_CONFLICT, str(exc))


@router.post("", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED)
def create_run(
    body: RunCreate,
    session: SessionDep,
    settings: SettingsDep,
    queue: QueueDep,
    user: Researcher,
) -> Run:
    """Validate a TrainConfig, commit a pending run, then queue it.

    A user may have at most ``PCAIL_MAX_ACTIVE_RUNS`` pending or running runs.
    """
    service.check_active_cap(session, user.id, settings, 1)
    run = service.new_run(
        session,
        body.config,
        user_id=user.id,
        name=body.name,
        dataset_id=body.dataset_id,
        label_set_id=body.label_set_id,
        roots=settings.allowed_dataset_roots,
        allowed_envs=settings.allowed_envs,
    )
    service.submit(session, queue, [run])
    return run


SortKey = Annotated[
    Literal[
        "id",
        "name",
        "status",
        "algo",
        "env_id",
        "score",
        "created_at",
        "started_at",
        "finished_at",
        "progress",
    ],
    Query(description="Column to sort by."),
]
"""The columns of :data:`pcail_service.crud.RUN_SORT_COLUMNS`."""
RunIds = Annotated[
    list[Annotated[int, Field(ge=1, le=2**31 - 1)]] | None,
    Query(max_length=500, description="Only these runs."),
]


@router.get(
    "",
    response_model=Page[RunSummary],
    responses={304: {"description": "Not modified: the ``ETag`` sent matches."}},
)
def list_runs(
    request: Request,
    session: SessionDep,
    _: Labeler,
    status_: Annotated[list[RunStatus] | None, Query(alias="status")] = None,
    algo: str | None = None,
    env_id: str | None = None,
    tag: Annotated[
        list[Annotated[str, Field(max_length=200)]] | None,
        Query(
            max_length=20,
            description="Part of a tag; several: the run has a tag matching each.",
        ),
    ] = None,
    sweep_id: QueryId = None,
    q: Annotated[
        str | None, Query(max_length=200, description="Part of the run's name.")
    ] = None,
    ids: RunIds = None,
    sort: SortKey = "id",
    order: Annotated[Literal["asc", "desc"], Query()] = "desc",
    offset: Offset = 0,
    limit: Limit = 50,
) -> Response:
    """Runs filtered by status, method, task, tag, sweep, name or id; sorted.

    The default is newest first; runs without a value of the sort column
    (no score yet) come last in either order. Each run is a summary (no
    config, traceback or notes: ``GET /runs/{id}`` has them). The answer
    carries an ``ETag``; a request whose ``If-None-Match`` matches it gets
    304 and no body (browsers do this by themselves).
    """
    keep = crud.RunFilter(
        statuses=[s.value for s in status_ or []],
        algo=algo,
        env_id=env_id,
        sweep_id=sweep_id,
        tags=tag or [],
        name_part=q,
        ids=ids or [],
    )
    data, count = crud.run_summaries(session, keep, sort, order, offset, limit)
    body = _SUMMARY_PAGE.dump_json(
        _SUMMARY_PAGE.validate_python({"data": data, "count": count})
    )
    return etagged(request, body)


_SUMMARY_PAGE = TypeAdapter(Page[RunSummary])


@router.get("/{run_id}", response_model=RunPublic)
def get_run(
    user: Labeler, run_id: Id, request: Request, session: SessionDep
) -> Response:
    """One run (labelers: its config without server paths), with an ``ETag``."""
    run = _public(run_or_404(session, run_id), blind.is_blind(user))
    return etagged_model(request, _RUN, run)


_RUN = TypeAdapter(RunPublic)


def _public(run: Run, hide_paths: bool) -> RunPublic:
    """The run as shown; ``hide_paths`` (labelers) drops server paths from its
    config."""
    out = RunPublic.model_validate(run)
    if hide_paths:
        out.config = blind.without_paths(out.config)
    return out


@router.post("/{run_id}/cancel", response_model=RunPublic)
def cancel_run(run: OwnedRunDep, session: SessionDep) -> Run:
    """Cancel a pending run now, or ask a running one to stop (metrics are kept).

    Only the run's owner or an admin may cancel, retry or delete it.
    """
    try:
        service.cancel(session, run)
    except service.Conflict as exc:
        raise _conflict(exc) from exc
    return run


@router.post(
    "/{run_id}/retry", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED
)
def retry_run(
    run: OwnedRunDep,
    session: SessionDep,
    settings: SettingsDep,
    queue: QueueDep,
    user: Researcher,
) -> Run:
    """Start a new attempt; a lost run resumes from its last checkpoint."""
    service.check_active_cap(session, user.id, settings, 1)
    try:
        service.retry(session, run)
    except service.Conflict as exc:
        raise _conflict(exc) from exc
    service.submit(session, queue, [run])
    return run


@router.post(
    "/{run_id}/clone", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED
)
def clone_run(
    run_id: Id,
    body: RunClone,
    session: SessionDep,
    settings: SettingsDep,
    queue: QueueDep,
    user: Researcher,
) -> Run:
    """Launch a copy of a run with changes merged into its config.

    Anyone who may launch runs may clone anyone's run; the copy is theirs.
    """
    source = run_or_404(session, run_id)
    service.check_active_cap(session, user.id, settings, 1)
    run = service.new_run(
        session,
        service.clone_config(source, body.changes),
        user_id=user.id,
        name=body.name or source.name,
        label_set_id=source.label_set_id,
        parent_id=source.id,
        roots=settings.allowed_dataset_roots,
        allowed_envs=settings.allowed_envs,
    )
    service.submit(session, queue, [run])
    return run


@router.delete("/{run_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_run(run: OwnedRunDep, session: SessionDep, store: ArtifactsDep) -> Response:
    """Delete a finished run with its metrics, rollouts and artifacts."""
    if run.status not in TERMINAL:
        raise HTTPException(
            status.HTTP_409_CONFLICT, f"run {run.id} is {run.status}; cancel it first"
        )
    prefix = run.out_prefix
    session.delete(run)
    session.commit()
    if prefix:
        store.delete_prefix(prefix)
    return Response(status_code=status.HTTP_204_NO_CONTENT)
