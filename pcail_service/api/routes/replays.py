"""3D replays: viser scene recordings of rollouts and demonstrations, the viewer.

A replay is built from the stored recording on first request
(:func:`pcail.replay.build.build_replay`) and kept in the artifact store
beside it (:func:`replay_key`), so every viewer gets the same file and no
viewer state lives on the server. Its timeline (per-frame values) is
computed on each request. The viewer page and viser's client are static and
public; everything carrying data needs the labeler role, like the rest of
the API. ``docs/replay.md`` describes the viewer.
"""

from __future__ import annotations

import dataclasses
from importlib.metadata import version
from typing import TYPE_CHECKING, Annotated, Any
from urllib.parse import urlsplit

from fastapi import APIRouter, HTTPException, Query, Request, Response, status
from fastapi.responses import FileResponse, PlainTextResponse

from pcail.replay.assets import VIEWER_DIR, VIEWER_FILES, viser_client_index
from pcail_service import blind, crud, csp
from pcail_service.api.routes.datasets import read_dataset_file
from pcail_service.api.routes.run_outputs import read_recording
from pcail_service.artifacts import ArtifactStore
from pcail_service.deps import (
    ArtifactsDep,
    Id,
    Labeler,
    SessionDep,
    SettingsDep,
    check_run_exists,
    rollout_or_404,
)
from pcail_service.models import Dataset, Rollout, User
from pcail_service.schemas.runs import RolloutPublic

if TYPE_CHECKING:
    from pcail.replay.episode import Episode

router = APIRouter(tags=["replays"])

REPLAY_FORMAT = 1
"""Bumped when replays of the same recording change; old cached files are ignored."""
VISER_FILE: dict[int | str, dict[str, Any]] = {
    200: {"content": {"application/octet-stream": {}}}
}
GhostDataset = Annotated[
    int | None,
    Query(ge=1, le=2**31 - 1, description="Overlay a trajectory of this dataset."),
]
GhostTrajectory = Annotated[
    int, Query(ge=0, le=2**31 - 1, description="Which trajectory to overlay.")
]


def replay_key(source_key: str, ghost: str = "") -> str:
    """Where the replay of ``source_key`` is kept (tagged with the viser version).

    Args:
        source_key: A recording's artifact key (``runs/3/replays/<id>.json.gz``)
            or ``replays/datasets/<content hash>/<trajectory>``.
        ghost: Identifies an overlaid episode, if any.
    """
    stem = source_key.removesuffix(".json.gz")
    tag = f"r{REPLAY_FORMAT}-viser{version('viser')}{ghost}"
    return f"{stem}.{tag}.viser"


def _unprocessable(exc: Exception) -> HTTPException:
    return HTTPException(status.HTTP_422_UNPROCESSABLE_CONTENT, str(exc))


def _recording(store: ArtifactStore, rollout: Rollout) -> Episode:
    from pcail.replay.episode import from_recording
    from pcail.replay.task_scenes import ReplayError

    recording = read_recording(store, rollout)
    try:
        return from_recording(recording)
    except (ReplayError, KeyError) as exc:
        raise _unprocessable(exc) from exc


def _trajectory(
    store: ArtifactStore,
    session: SessionDep,
    settings: SettingsDep,
    dataset_id: Id,
    index: Id,
    user: User,
) -> tuple[Episode, Dataset]:
    """A dataset trajectory as an episode, with its dataset (blind for labelers)."""
    from pcail.replay.episode import from_trajectory
    from pcail.replay.task_scenes import ReplayError

    row = session.get(Dataset, dataset_id)
    if row is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no dataset {dataset_id}")
    if not 0 <= index < row.n_trajectories:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"dataset {dataset_id} has no trajectory {index}"
        )
    data = read_dataset_file(row, store, settings)
    try:
        episode = from_trajectory(data, index)
    except ReplayError as exc:
        raise _unprocessable(exc) from exc
    if blind.is_blind(user):
        episode = dataclasses.replace(
            episode, info=blind.meta(episode.info), series=blind.series(episode.series)
        )
    return episode, row


def _replay(
    store: ArtifactStore, key: str, episode: Episode, ghost: Episode | None
) -> Response:
    from pcail.replay.build import build_replay
    from pcail.replay.task_scenes import ReplayError

    try:
        data = store.get_bytes(key)
    except FileNotFoundError:
        try:
            data = build_replay(episode, ghost=ghost)
        except ReplayError as exc:
            raise _unprocessable(exc) from exc
        store.put_bytes(key, data)
    return Response(
        data,
        media_type="application/octet-stream",
        headers={"Cache-Control": "private, max-age=3600"},
    )


def _timeline(episode: Episode, ghost: Episode | None) -> dict[str, Any]:
    from pcail.replay.task_scenes import ReplayError
    from pcail.replay.timeline import timeline

    try:
        return timeline(episode, ghost=ghost)
    except ReplayError as exc:
        raise _unprocessable(exc) from exc


def _with_ghost(
    store: ArtifactStore,
    session: SessionDep,
    settings: SettingsDep,
    dataset_id: int | None,
    index: int,
    user: User,
) -> tuple[Episode | None, str]:
    if dataset_id is None:
        return None, ""
    ghost, row = _trajectory(store, session, settings, dataset_id, index, user)
    tag = "-blind" if blind.is_blind(user) else ""
    return ghost, f"-ghost-{row.content_hash[:16]}-{index}{tag}"


@router.get("/runs/{run_id}/rollouts/latest", response_model=RolloutPublic)
def latest_rollout(_: Labeler, run_id: Id, session: SessionDep) -> Rollout:
    """The run's newest recorded evaluation episode (404 until there is one)."""
    check_run_exists(session, run_id)
    rollout = crud.latest_rollout(session, run_id)
    if rollout is None:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"run {run_id} has no rollout yet"
        )
    return rollout


@router.get(
    "/runs/{run_id}/rollouts/{rollout_id}/replay",
    response_class=Response,
    responses=VISER_FILE,
)
def rollout_replay(
    run_id: Id,
    rollout_id: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
    ghost_dataset: GhostDataset = None,
    ghost_trajectory: GhostTrajectory = 0,
) -> Response:
    """The episode as a viser scene recording (``.viser``), optionally with a ghost."""
    rollout = rollout_or_404(session, run_id, rollout_id)
    ghost, tag = _with_ghost(
        store, session, settings, ghost_dataset, ghost_trajectory, user
    )
    episode = _recording(store, rollout)
    return _replay(store, replay_key(rollout.artifact_key, tag), episode, ghost)


@router.get("/runs/{run_id}/rollouts/{rollout_id}/timeline")
def rollout_timeline(
    run_id: Id,
    rollout_id: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
    ghost_dataset: GhostDataset = None,
    ghost_trajectory: GhostTrajectory = 0,
) -> dict[str, Any]:
    """Per-frame values of the replay (return so far, rewards...) and its timing."""
    rollout = rollout_or_404(session, run_id, rollout_id)
    ghost, _tag = _with_ghost(
        store, session, settings, ghost_dataset, ghost_trajectory, user
    )
    episode = _recording(store, rollout)
    return _timeline(episode, ghost)


@router.get(
    "/datasets/{dataset_id}/trajectories/{index}/replay",
    response_class=Response,
    responses=VISER_FILE,
)
def trajectory_replay(
    dataset_id: Id,
    index: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
) -> Response:
    """A demonstration trajectory as a viser scene recording (``.viser``)."""
    episode, row = _trajectory(store, session, settings, dataset_id, index, user)
    tag = "-blind" if blind.is_blind(user) else ""
    key = replay_key(f"replays/datasets/{row.content_hash}/{index}{tag}")
    return _replay(store, key, episode, None)


@router.get("/datasets/{dataset_id}/trajectories/{index}/timeline")
def trajectory_timeline(
    dataset_id: Id,
    index: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
) -> dict[str, Any]:
    """Per-frame values of a demonstration's replay (labelers: no ground-truth
    confidence, rewards or return)."""
    episode, _row = _trajectory(store, session, settings, dataset_id, index, user)
    return _timeline(episode, None)


@router.get("/viewer/", include_in_schema=False)
def viewer_page() -> FileResponse:
    """The replay viewer page (its query parameters: ``page.js``)."""
    return FileResponse(VIEWER_DIR / "viewer.html")


CLIENT_PARAMETERS = frozenset({"playbackPath", "darkMode", "hideViserLogo"})
"""The only query parameters the client page accepts (never ``websocket``)."""


def _client_query_problem(request: Request) -> str | None:
    """Why the client may not open with this query, or None.

    The client would connect to any ``?websocket=`` server and render its HTML
    on this origin, and play any ``?playbackPath=`` file (which can hold HTML
    too): only replays of this service (``blob:`` URLs the viewer made, or
    same-origin paths) are allowed, and no other parameter.
    """
    unknown = sorted(set(request.query_params) - CLIENT_PARAMETERS)
    if unknown:
        return (
            f"the 3D client takes only {', '.join(sorted(CLIENT_PARAMETERS))}; "
            f"refused: {', '.join(unknown)} (it connects to no websocket server)"
        )
    target = request.query_params.get("playbackPath")
    if target is None:
        return None
    parts = urlsplit(target)
    if parts.scheme == "blob":
        parts = urlsplit(parts.path)
    elif not parts.scheme and not parts.netloc:
        return None  # a path on this service
    host = request.headers.get("host", "")
    if parts.scheme in ("http", "https") and parts.netloc.lower() == host.lower():
        return None
    return "playbackPath must be a replay of this service (its own origin)"


@router.get("/viewer/client/", include_in_schema=False)
def viser_client(request: Request) -> Response:
    """viser's own client build, which plays ``?playbackPath=<.viser URL>``.

    It is refused (400) with a ``websocket`` target, another parameter, or a
    replay from another origin; it is served with its own CSP
    (:func:`pcail_service.csp.viser_client_policy`).
    """
    problem = _client_query_problem(request)
    if problem is not None:
        return PlainTextResponse(problem, status_code=status.HTTP_400_BAD_REQUEST)
    index = viser_client_index()
    policy = csp.viser_client_policy(index, index.stat().st_mtime_ns)
    return FileResponse(index, headers={"Content-Security-Policy": policy})


@router.get("/viewer/{name}", include_in_schema=False)
def viewer_file(name: str) -> FileResponse:
    """The viewer's scripts and style sheet."""
    if name not in VIEWER_FILES:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no viewer file {name!r}")
    return FileResponse(VIEWER_DIR / name)
