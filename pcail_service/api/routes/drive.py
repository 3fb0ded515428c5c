"""Driving tasks from the browser: recording datasets, sessions, the websocket.

``POST /drive/sessions`` checks what is asked (the task, a recording dataset
of that task) and returns a session; its websocket
``/drive/sessions/{id}/ws?access_token=...`` runs the episodes
(:mod:`pcail_service.drive.connection`), simulated in this process (see
:mod:`pcail_service.drive`). ``GET /drive/practice`` is an operator's progression.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, HTTPException, Query, WebSocket, status
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse

from pcail.config import ConfigError
from pcail.envs.usv.batched import TaskParams
from pcail_service import crud
from pcail_service.api.routes.datasets import name_taken
from pcail_service.db import session_factory
from pcail_service.deps import (
    SESSION_COOKIE,
    ArtifactsDep,
    CurrentUser,
    Id,
    Labeler,
    Researcher,
    SessionDep,
    SettingsDep,
    _user_of,
)
from pcail_service.drive import recording_datasets
from pcail_service.drive import sessions as service
from pcail_service.drive.connection import DriveConnection, Ended, SessionSpec
from pcail_service.drive.episode import DRIVABLE_TASKS, DrivenEpisode
from pcail_service.models import Dataset, DriveSession, Role, User
from pcail_service.schemas.datasets import DatasetPublic
from pcail_service.schemas.drive import (
    DriveSessionCreate,
    DriveSessionPublic,
    DriveTaskPublic,
    PracticeEpisode,
    PracticeSummary,
    RecordingDatasetCreate,
)

router = APIRouter(prefix="/drive", tags=["drive"])
WS_PATH = "/api/v1/drive/sessions/{id}/ws"


def _drivable(env_id: str) -> None:
    if env_id not in DRIVABLE_TASKS:
        raise ConfigError(
            "env_id",
            f"{env_id!r} has no keyboard or gamepad mapping; drivable tasks: "
            f"{', '.join(DRIVABLE_TASKS)}",
        )


@router.get("/tasks", response_model=list[DriveTaskPublic])
def list_tasks(_: Labeler) -> list[DriveTaskPublic]:
    """The tasks that can be driven, with their control rate."""
    task = TaskParams()
    return [
        DriveTaskPublic(
            env_id=DrivenEpisode.env_id,
            control_period=task.control_period,
            max_steps=task.max_steps,
            inputs=["throttle", "steering"],
        )
    ]


@router.post(
    "/datasets", response_model=DatasetPublic, status_code=status.HTTP_201_CREATED
)
def create_recording_dataset(
    body: RecordingDatasetCreate,
    store: ArtifactsDep,
    session: SessionDep,
    user: Researcher,
) -> Dataset:
    """A new, empty dataset to record driven episodes into."""
    _drivable(body.env_id)
    if crud.dataset_named(session, body.name) is not None:
        raise HTTPException(status.HTTP_409_CONFLICT, name_taken(body.name))
    row = recording_datasets.create_recording_dataset(
        session,
        store,
        name=body.name,
        env_id=body.env_id,
        user=user,
    )
    session.commit()
    return row


@router.post(
    "/sessions", response_model=DriveSessionPublic, status_code=status.HTTP_201_CREATED
)
def create_session(
    body: DriveSessionCreate, session: SessionDep, user: Labeler
) -> DriveSessionPublic:
    """Start a drive session: a task, and a recording dataset of that task."""
    _drivable(body.env_id)
    dataset = session.get(Dataset, body.dataset_id)
    if dataset is None:
        raise ConfigError("dataset_id", f"no dataset with id {body.dataset_id}")
    if not recording_datasets.is_recording(dataset):
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            f"dataset_id: {dataset.name} ({dataset.source}) is not a recording "
            "dataset; driven episodes go only into datasets made for them "
            "(POST /drive/datasets)",
        )
    if dataset.env_id != body.env_id:
        raise ConfigError(
            "dataset_id",
            f"{dataset.name} holds {dataset.env_id} episodes, not {body.env_id}",
        )
    row = DriveSession(user_id=user.id, **body.model_dump())
    session.add(row)
    session.commit()
    return _public(row)


def _public(row: DriveSession) -> DriveSessionPublic:
    return DriveSessionPublic.model_validate(
        {
            **{
                k: getattr(row, k)
                for k in DriveSessionPublic.model_fields
                if k != "websocket"
            },
            "websocket": WS_PATH.format(id=row.id),
        }
    )


@router.get("/practice", response_model=PracticeSummary)
def practice_summary(
    session: SessionDep,
    user: CurrentUser,
    user_id: Annotated[
        int | None,
        Query(ge=1, le=2**31 - 1, description="The operator (default: the caller)."),
    ] = None,
    env_id: Annotated[str | None, Query(max_length=64)] = None,
) -> PracticeSummary:
    """An operator's driven episodes in order, and the task metrics over them."""
    operator = user if user_id is None else session.get(User, user_id)
    if operator is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no user {user_id}")
    if operator.id != user.id and user.role == Role.labeler.value:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN, "user_id: labelers see only their own practice"
        )
    episodes = service.practice(session, operator.id, env_id)
    return PracticeSummary(
        user_id=operator.id,
        operator=operator.email,
        episodes=[
            PracticeEpisode(
                session_id=e.session_id,
                episode=e.index,
                dataset_id=e.dataset_id,
                trajectory=e.trajectory,
                outcome=e.outcome,
                steps=e.steps,
                ret=e.ret,
                success=e.success,
                safe=not e.collision,
                path_efficiency=e.path_efficiency,
                min_clearance=e.min_clearance,
                ended_at=e.ended_at,
            )
            for e in episodes
        ],
        **service.practice_rates(episodes),
    )


@router.websocket("/sessions/{session_id}/ws")
async def drive_socket(
    websocket: WebSocket,
    session_id: Id,
    settings: SettingsDep,
    store: ArtifactsDep,
    access_token: str | None = None,
) -> None:
    """Drive the session's episodes (protocol: :mod:`pcail_service.drive.connection`).

    Browsers are signed in by the session cookie (from the page's own origin
    only); scripts may pass ``?access_token=`` (never written to the log).
    """
    factory = session_factory(settings.sqlalchemy_url)
    token = access_token
    if token is None:
        token = websocket.cookies.get(SESSION_COOKIE)
        origin = websocket.headers.get("origin")
        host = websocket.headers.get("host", "")
        if origin is not None and origin.split("://", 1)[-1] != host:
            token = None  # a page of another site cannot use this browser's cookie

    def claim() -> SessionSpec:
        with factory() as session:
            try:
                user = _user_of(session, token)
            except HTTPException as exc:
                raise service.SessionRefused(exc.status_code, str(exc.detail)) from exc
            return service.claim(session, session_id, user)

    try:
        spec = await run_in_threadpool(claim)
    except service.SessionRefused as exc:
        await websocket.send_denial_response(
            JSONResponse({"detail": str(exc)}, status_code=exc.status)
        )
        return
    cache = Path(settings.work_root) / "cache"

    def persist(ended: Ended) -> int | None:
        with factory() as session:
            return service.store_episode(session, store, cache, ended)

    await websocket.accept()
    try:
        await DriveConnection(websocket, spec, persist).run()
    finally:
        with factory() as session:
            service.close(session, spec.session_id)
