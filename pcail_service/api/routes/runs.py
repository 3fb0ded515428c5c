"""Runs: launch, list, inspect, cancel, retry, clone, delete; metrics and rollouts."""

from __future__ import annotations

import asyncio
import gzip
import json
import time
from collections.abc import AsyncIterator
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from fastapi import (
    APIRouter,
    Depends,
    HTTPException,
    Query,
    Request,
    Response,
    status,
)
from fastapi.concurrency import run_in_threadpool
from fastapi.sse import EventSourceResponse, ServerSentEvent
from pydantic import Field, TypeAdapter
from sqlalchemy import func, select

from pcail_service import blind, metrics
from pcail_service import runs as service
from pcail_service.artifacts import ArtifactStore
from pcail_service.db import session_factory
from pcail_service.deps import (
    Id,
    Labeler,
    Limit,
    Offset,
    QueryId,
    Researcher,
    SessionDep,
    SettingsDep,
    StreamCallerDep,
    check_owner,
    lookup_user,
)
from pcail_service.etags import etagged
from pcail_service.models import TERMINAL, Rollout, Run, RunStatus, RunTag, User
from pcail_service.run_feed import RunFeeds, Tick
from pcail_service.schemas.common import Page
from pcail_service.schemas.runs import (
    MetricSeries,
    RolloutPublic,
    RunClone,
    RunCreate,
    RunLog,
    RunMetrics,
    RunPublic,
    RunSummary,
)
from pcail_service.settings import Settings
from pcail_service.streams import StreamCaller, StreamSlots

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


def _get(session: SessionDep, run_id: Id) -> Run:
    run = session.get(Run, run_id)
    if run is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no run {run_id}")
    return run


def _owned(session: SessionDep, run_id: int, user: User) -> Run:
    run = _get(session, run_id)
    check_owner(user, run.created_by_id, f"run {run_id}")
    return run


def _conflict(exc: service.Conflict) -> HTTPException:
    return HTTPException(status.HTTP_409_CONFLICT, str(exc))


@router.post("", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED)
def create_run(
    body: RunCreate, request: Request, session: SessionDep, user: Researcher
) -> Run:
    """Validate a TrainConfig, commit a pending run, then queue it.

    A user may have at most ``PCAIL_MAX_ACTIVE_RUNS`` pending or running runs.
    """
    service.check_active_cap(session, user.id, request.app.state.settings, 1)
    run = service.new_run(
        session,
        body.config,
        user_id=user.id,
        name=body.name,
        dataset_id=body.dataset_id,
        label_set_id=body.label_set_id,
        roots=request.app.state.settings.allowed_dataset_roots,
        allowed_envs=request.app.state.settings.allowed_envs,
    )
    service.submit(session, request.app.state.queue, [run])
    return run


SORTABLE = {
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
    where: list[Any] = []
    if status_:
        where.append(Run.status.in_([s.value for s in status_]))
    if algo:
        where.append(Run.algo == algo)
    if env_id:
        where.append(Run.env_id == env_id)
    if sweep_id is not None:
        where.append(Run.sweep_id == sweep_id)
    for part in (t.strip() for t in tag or []):
        if part:
            matching = func.lower(RunTag.tag).contains(part.lower(), autoescape=True)
            where.append(Run.id.in_(select(RunTag.run_id).where(matching)))
    if q:
        where.append(Run.name.contains(q, autoescape=True))
    if ids:
        where.append(Run.id.in_(ids))
    column = SORTABLE[sort]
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
    body = _SUMMARY_PAGE.dump_json(
        _SUMMARY_PAGE.validate_python({"data": data, "count": count or 0})
    )
    return etagged(request, body)


_SUMMARY_COLUMNS = [
    getattr(Run, name)
    for name in RunSummary.model_fields
    if name not in ("seed", "tags")
]
_SUMMARY_PAGE = TypeAdapter(Page[RunSummary])


@router.get("/{run_id}", response_model=RunPublic)
def get_run(run_id: Id, session: SessionDep, user: Labeler) -> RunPublic:
    """One run (labelers: its config without server paths)."""
    return _public(_get(session, run_id), blind.is_blind(user))


def _public(run: Run, hide_paths: bool) -> RunPublic:
    """The run as shown; ``hide_paths`` (labelers) drops server paths from its
    config."""
    out = RunPublic.model_validate(run)
    if hide_paths:
        out.config = blind.without_paths(out.config)
    return out


@router.post("/{run_id}/cancel", response_model=RunPublic)
def cancel_run(run_id: Id, session: SessionDep, user: Researcher) -> Run:
    """Cancel a pending run now, or ask a running one to stop (metrics are kept).

    Only the run's owner or an admin may cancel, retry or delete it.
    """
    run = _owned(session, run_id, user)
    try:
        service.cancel(session, run)
    except service.Conflict as exc:
        raise _conflict(exc) from exc
    return run


@router.post(
    "/{run_id}/retry", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED
)
def retry_run(
    run_id: Id, request: Request, session: SessionDep, user: Researcher
) -> Run:
    """Start a new attempt; a lost run resumes from its last checkpoint."""
    run = _owned(session, run_id, user)
    service.check_active_cap(session, user.id, request.app.state.settings, 1)
    try:
        service.retry(session, run)
    except service.Conflict as exc:
        raise _conflict(exc) from exc
    service.submit(session, request.app.state.queue, [run])
    return run


@router.post(
    "/{run_id}/clone", response_model=RunPublic, status_code=status.HTTP_202_ACCEPTED
)
def clone_run(
    run_id: Id, body: RunClone, request: Request, session: SessionDep, user: Researcher
) -> Run:
    """Launch a copy of a run with changes merged into its config.

    Anyone who may launch runs may clone anyone's run; the copy is theirs.
    """
    source = _get(session, run_id)
    service.check_active_cap(session, user.id, request.app.state.settings, 1)
    run = service.new_run(
        session,
        service.clone_config(source, body.changes),
        user_id=user.id,
        name=body.name or source.name,
        label_set_id=source.label_set_id,
        parent_id=source.id,
        roots=request.app.state.settings.allowed_dataset_roots,
        allowed_envs=request.app.state.settings.allowed_envs,
    )
    service.submit(session, request.app.state.queue, [run])
    return run


@router.delete("/{run_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_run(
    run_id: Id, request: Request, session: SessionDep, user: Researcher
) -> Response:
    """Delete a finished run with its metrics, rollouts and artifacts."""
    run = _owned(session, run_id, user)
    if run.status not in TERMINAL:
        raise HTTPException(
            status.HTTP_409_CONFLICT, f"run {run_id} is {run.status}; cancel it first"
        )
    prefix = run.out_prefix
    session.delete(run)
    session.commit()
    if prefix:
        store: ArtifactStore = request.app.state.artifacts
        store.delete_prefix(prefix)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


@router.get("/{run_id}/metrics/keys", response_model=list[str])
def metric_keys(run_id: Id, session: SessionDep, _: Labeler) -> list[str]:
    """Every metric key the run has points for."""
    return metrics.run_keys(session, _get(session, run_id).id)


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
    run = _get(session, run_id)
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
    run = _get(session, run_id)
    points = points or max_points or 2000
    return _series(session, run.id, ["schedule/*"], since, points)


def _series(
    session: Any, run_id: int, patterns: list[str], since: int | None, max_points: int
) -> RunMetrics:
    names = metrics.resolve_keys(session, run_id, patterns)
    series = metrics.read_series(session, run_id, names, since, max_points)
    steps = [s.steps[-1] for s in series if s.steps]
    return RunMetrics(run_id=run_id, series=series, last_step=max(steps, default=since))


@router.get("/{run_id}/rollouts", response_model=list[RolloutPublic])
def list_rollouts(run_id: Id, session: SessionDep, _: Labeler) -> list[Rollout]:
    """Recorded evaluation episodes, oldest first."""
    run = _get(session, run_id)
    stmt = select(Rollout).where(Rollout.run_id == run.id).order_by(Rollout.id)
    return list(session.scalars(stmt))


@router.get("/{run_id}/log", response_model=RunLog)
def run_log(
    run_id: Id,
    request: Request,
    session: SessionDep,
    _: Labeler,
    tail: Annotated[
        int, Query(ge=1, le=2**24, description="At most this many bytes, the last.")
    ] = 65536,
) -> RunLog:
    """The end of the run's ``run.log`` (empty until the worker has written one)."""
    run = _get(session, run_id)
    store: ArtifactStore = request.app.state.artifacts
    try:
        raw = store.get_bytes(f"{run.out_prefix or f'runs/{run.id}'}/run.log")
    except FileNotFoundError:
        raw = b""
    kept = raw[-tail:]
    return RunLog(
        run_id=run.id,
        size=len(raw),
        truncated=len(kept) < len(raw),
        text=kept.decode("utf-8", errors="replace"),
    )


@router.get("/{run_id}/rollouts/{rollout_id}/recording")
def rollout_recording(
    run_id: Id, rollout_id: Id, request: Request, session: SessionDep, _: Labeler
) -> dict[str, Any]:
    """The recorded episode itself (per-step simulator state and more)."""
    rollout = session.get(Rollout, rollout_id)
    if rollout is None or rollout.run_id != run_id:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"run {run_id} has no rollout {rollout_id}"
        )
    store: ArtifactStore = request.app.state.artifacts
    try:
        raw = store.get_bytes(rollout.artifact_key)
    except FileNotFoundError as exc:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, "the recording's artifact is gone"
        ) from exc
    return json.loads(gzip.decompress(raw))


@dataclass(frozen=True)
class _Slot:
    """A stream's caller and the lease of the slot it holds."""

    caller: StreamCaller
    lease: int


async def _stream_slot(
    request: Request, caller: StreamCallerDep
) -> AsyncIterator[_Slot]:
    """One of the caller's stream slots, held until the stream ends (429 if none)."""
    slots: StreamSlots = request.app.state.stream_slots
    lease = await run_in_threadpool(slots.take, caller.user_id)
    try:
        yield _Slot(caller, lease)
    finally:
        await run_in_threadpool(slots.give_back, lease)


def _existing_run_id(run_id: Id, settings: SettingsDep, _: StreamCallerDep) -> int:
    """A run id the caller may stream (checked in a short session, after the
    token, before the stream starts)."""
    with session_factory(settings.sqlalchemy_url)() as session:
        return _get(session, run_id).id


@router.get(
    "/{run_id}/events",
    response_class=EventSourceResponse,
    responses={429: {"description": "The caller has too many streams open."}},
)
async def run_events(
    run_id: Annotated[int, Depends(_existing_run_id)],
    slot: Annotated[_Slot, Depends(_stream_slot)],
    request: Request,
    settings: SettingsDep,
    since: Since = None,
) -> AsyncIterator[ServerSentEvent]:
    """Server-sent events: ``status`` on each change, ``metrics`` with new points.

    The stream ends after the run reaches a final status, and as soon as its
    token stops being valid (revoked, signed out, user deactivated). Browsers
    pass the token as ``?access_token=`` (EventSource sends no headers) or
    use the session cookie. A user has at most ``PCAIL_SSE_STREAMS_PER_USER``
    streams open across every API process (429 beyond). After its first
    read (everything after ``since``), a stream takes the run's shared feed
    (pcail_service.run_feed: one poll per run and process, whatever the number of
    streams); no database connection is held between polls.
    """
    poll = _Poller(settings, run_id, since, slot.caller)
    slots: StreamSlots = request.app.state.stream_slots
    feeds: RunFeeds = request.app.state.run_feeds
    renewed = time.monotonic()
    async with feeds.subscribe(run_id, slot.caller.token) as ticks:
        run, batch = await run_in_threadpool(poll.step)
        while True:
            if run is not None:
                yield ServerSentEvent(event="status", data=run)
            if batch is not None:
                yield ServerSentEvent(event="metrics", data=batch)
            if poll.finished or await request.is_disconnected():
                return
            if time.monotonic() - renewed > slots.leases.ttl_s / 3:
                await run_in_threadpool(slots.renew, [slot.lease])
                renewed = time.monotonic()
            try:
                tick = await asyncio.wait_for(ticks.get(), 1 + 4 * settings.sse_poll_s)
            except TimeoutError:
                run, batch = None, None
                continue
            run, batch = poll.take(tick)


class _Poller:
    """What an event stream has sent so far, and the next things to send."""

    def __init__(
        self, settings: Settings, run_id: int, since: int | None, caller: StreamCaller
    ) -> None:
        self.factory = session_factory(settings.sqlalchemy_url)
        self.caller = caller
        self.run_id = run_id
        self.since = since
        self.cursors: dict[str, int] = {}
        self.status: str | None = None
        self.finished = False

    def step(self) -> tuple[RunPublic | None, RunMetrics | None]:
        """The stream's first read: the run and every point after ``since``."""
        with self.factory() as session:
            run = session.get(Run, self.run_id)
            if run is None or lookup_user(session, self.caller.token) is None:
                self.finished = True
                return None, None
            keys = metrics.run_keys(session, self.run_id)
            found = metrics.read_series(session, self.run_id, keys, self.since, 100_000)
            return self._news(RunPublic.model_validate(run), found)

    def take(self, tick: Tick) -> tuple[RunPublic | None, RunMetrics | None]:
        """What a feed's tick adds for this stream (it ends if its token did)."""
        if tick.run is None or self.caller.token in tick.invalid_tokens:
            self.finished = True
            return None, None
        return self._news(tick.run, tick.series)

    def _news(
        self, run: RunPublic, found: list[MetricSeries]
    ) -> tuple[RunPublic | None, RunMetrics | None]:
        changed = run.status != self.status
        self.status = run.status
        self.finished = run.status in TERMINAL
        series = []
        for one in found:
            cursor = self.cursors.get(one.key, self.since)
            kept = [i for i, s in enumerate(one.steps) if cursor is None or s > cursor]
            if kept:
                steps = [one.steps[i] for i in kept]
                values = [one.values[i] for i in kept]
                self.cursors[one.key] = steps[-1]
                series.append(MetricSeries(key=one.key, steps=steps, values=values))
        last = max((s.steps[-1] for s in series), default=None)
        batch = RunMetrics(run_id=self.run_id, series=series, last_step=last)
        shown = None
        if changed:
            shown = run.model_copy()
            if self.caller.blind:
                shown.config = blind.without_paths(shown.config)
        return shown, batch if series else None
