"""What a run wrote: its recorded evaluation episodes (rollouts), each
episode's recording, and the end of its log."""

from __future__ import annotations

import gzip
import json
from typing import Annotated, Any

from fastapi import APIRouter, HTTPException, Query, Request, Response, status
from pydantic import TypeAdapter

from pcail_service import crud
from pcail_service.artifacts import ArtifactStore
from pcail_service.deps import (
    ArtifactsDep,
    Id,
    Labeler,
    RolloutDep,
    SessionDep,
    check_run_exists,
    run_or_404,
)
from pcail_service.etags import etagged_model
from pcail_service.models import Rollout
from pcail_service.schemas.runs import RolloutPublic, RunLog

router = APIRouter(prefix="/runs", tags=["runs"])


def read_recording(store: ArtifactStore, rollout: Rollout) -> dict[str, Any]:
    """The rollout's recording (a :mod:`pcail.recording_files` dict), from gzipped JSON.

    Raises:
        HTTPException: 404 when its artifact is gone.
    """
    try:
        raw = store.get_bytes(rollout.artifact_key)
    except FileNotFoundError as exc:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, "the recording's artifact is gone"
        ) from exc
    return json.loads(gzip.decompress(raw))


@router.get("/{run_id}/rollouts", response_model=list[RolloutPublic])
def list_rollouts(
    _: Labeler, run_id: Id, request: Request, session: SessionDep
) -> Response:
    """Recorded evaluation episodes, oldest first, with an ``ETag``."""
    # A rollout implies its run: the run is looked up only for an empty list.
    rollouts = crud.run_rollouts(session, run_id)
    if not rollouts:
        check_run_exists(session, run_id)
    return etagged_model(request, _ROLLOUTS, rollouts)


_ROLLOUTS = TypeAdapter(list[RolloutPublic])


@router.get("/{run_id}/log", response_model=RunLog)
def run_log(
    run_id: Id,
    request: Request,
    store: ArtifactsDep,
    session: SessionDep,
    _: Labeler,
    tail: Annotated[
        int, Query(ge=1, le=2**24, description="At most this many bytes, the last.")
    ] = 65536,
) -> Response:
    """The end of the run's ``run.log`` (empty until the worker has written
    one), with an ``ETag``."""
    run = run_or_404(session, run_id, tags=False)
    try:
        raw = store.get_bytes(f"{run.out_prefix or f'runs/{run.id}'}/run.log")
    except FileNotFoundError:
        raw = b""
    kept = raw[-tail:]
    log = RunLog(
        run_id=run.id,
        size=len(raw),
        truncated=len(kept) < len(raw),
        text=kept.decode("utf-8", errors="replace"),
    )
    return etagged_model(request, _LOG, log)


_LOG = TypeAdapter(RunLog)


@router.get("/{run_id}/rollouts/{rollout_id}/recording")
def rollout_recording(
    _: Labeler, rollout: RolloutDep, store: ArtifactsDep
) -> dict[str, Any]:
    """The recorded episode itself (per-step simulator state and more)."""
    return read_recording(store, rollout)
