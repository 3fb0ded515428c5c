"""Demonstration datasets: register a server file, upload, browse trajectories."""

from __future__ import annotations

import logging
import re
import tempfile
from pathlib import Path
from typing import Annotated
from zipfile import BadZipFile

import numpy as np
from fastapi import APIRouter, Form, HTTPException, Query, UploadFile, status

from pcail.data import Dataset as PcailDataset
from pcail.data import DatasetError
from pcail.data.stats import summarize
from pcail_service import blind, crud
from pcail_service import datasets as service
from pcail_service.artifacts import ArtifactStore
from pcail_service.deps import (
    ArtifactsDep,
    Id,
    Labeler,
    Limit,
    Offset,
    Researcher,
    SessionDep,
    SettingsDep,
)
from pcail_service.models import Dataset, User
from pcail_service.schemas.common import Page
from pcail_service.schemas.datasets import (
    DatasetCreate,
    DatasetPublic,
    DatasetSummary,
    SourceSummary,
    TrajectoryArrays,
    TrajectoryPublic,
)
from pcail_service.settings import Settings


def read_dataset_file(
    row: Dataset, store: ArtifactStore, settings: Settings
) -> PcailDataset:
    """The dataset's file, loaded (cached); 409 when it cannot be read."""
    try:
        path = service.local_file(row, store, settings.work_root / "cache")
        return service.load_cached(path, row.env_id)
    except (OSError, DatasetError) as exc:
        log.warning("dataset %s: file unreadable: %s", row.id, exc)
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"The file of dataset {row.name!r} cannot be read on the server; "
            "ask an admin to check it.",
        ) from exc


log = logging.getLogger(__name__)
router = APIRouter(prefix="/datasets", tags=["datasets"])
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")


def _get(session: SessionDep, dataset_id: Id) -> Dataset:
    row = session.get(Dataset, dataset_id)
    if row is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no dataset {dataset_id}")
    return row


def _cap(settings: Settings) -> int:
    return int(settings.max_dataset_mb * 2**20)


def _name_free(session: SessionDep, name: str) -> None:
    if crud.dataset_named(session, name) is not None:
        raise HTTPException(status.HTTP_409_CONFLICT, name_taken(name))


def name_taken(name: str) -> str:
    """What to do when a dataset name is taken."""
    return (
        f"A dataset named {name!r} already exists: choose another name, or "
        "delete the existing one first (Datasets page, if it is yours and no "
        "run uses it)."
    )


_ARCHIVE_MISSING = re.compile(r"\('?(\w+) is not a file in the archive'?\)")


def upload_problem(exc: Exception, path: Path, filename: str) -> str:
    """A refusal of an uploaded file as a sentence: no server paths, no internals."""
    if isinstance(exc, DatasetError):
        text = str(exc).replace(str(path), filename).replace(f"{path.parent}/", "")
        if "pickle" in text.lower():
            return (
                f"{filename} holds Python objects (pickled arrays), which the "
                "service never loads; save plain numeric arrays (numpy.savez)."
            )
        text = _ARCHIVE_MISSING.sub(r"(it has no \1 array)", text)
        if text.startswith(f"{filename}: "):
            text = text[len(filename) + 2 :]
        return f"{filename} was not added: {text}."
    return (
        f"{filename} was not added: it is not a readable file of that format "
        "(damaged, or not what its name says)."
    )


@router.post("", response_model=DatasetPublic, status_code=status.HTTP_201_CREATED)
def register_dataset(
    body: DatasetCreate, session: SessionDep, settings: SettingsDep, user: Researcher
) -> Dataset:
    """Register a demonstration file that the server (and its workers) can read.

    The file must lie in one of the server's dataset folders
    (``PCAIL_DATASET_ROOTS``; by default its data dir and the bundled data).
    """
    _name_free(session, body.name)
    try:
        path = service.check_path(Path(body.path), settings.allowed_dataset_roots)
        row = service.register(
            session,
            name=body.name,
            path=path,
            env_id=body.env_id,
            source="file",
            user_id=user.id,
            max_bytes=_cap(settings),
            label=body.path,
        )
    except DatasetError as exc:
        session.rollback()
        raise HTTPException(status.HTTP_422_UNPROCESSABLE_CONTENT, str(exc)) from exc
    session.commit()
    return row


@router.post(
    "/upload", response_model=DatasetPublic, status_code=status.HTTP_201_CREATED
)
async def upload_dataset(
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Researcher,
    file: UploadFile,
    name: Annotated[str, Form(min_length=1, max_length=200)],
    env_id: Annotated[str | None, Form()] = None,
) -> Dataset:
    """Upload a demonstration file (any format ``load_dataset`` reads)."""
    limit = int(settings.max_upload_mb * 2**20)
    if file.size is not None and file.size > limit:
        raise HTTPException(
            status.HTTP_413_CONTENT_TOO_LARGE,
            f"upload is {file.size} bytes; the limit is {limit}",
        )
    _name_free(session, name)
    filename = _SAFE.sub("_", Path(file.filename or "upload.npz").name)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / filename
        with path.open("wb") as out:
            while chunk := await file.read(2**20):
                out.write(chunk)
        try:
            row = service.register(
                session,
                name=name,
                path=path,
                env_id=env_id,
                source="upload",
                user_id=user.id,
                max_bytes=_cap(settings),
                label=filename,
            )
        except (
            DatasetError,
            OSError,
            ValueError,
            KeyError,
            EOFError,
            BadZipFile,
        ) as exc:
            session.rollback()
            raise HTTPException(
                status.HTTP_422_UNPROCESSABLE_CONTENT,
                upload_problem(exc, path, filename),
            ) from exc
        key = f"datasets/{row.content_hash[:16]}/{filename}"
        store.put_file(key, path)
        local = store.local_dir(key)
        row.artifact_key = key
        row.path = str(local) if local is not None else f"artifact:{key}"
    session.commit()
    return row


@router.get("", response_model=Page[DatasetPublic], response_model_exclude_unset=True)
def list_datasets(
    session: SessionDep,
    user: Labeler,
    env_id: str | None = None,
    offset: Offset = 0,
    limit: Limit = 100,
) -> Page[DatasetPublic]:
    """Registered datasets, newest first, optionally of one task."""
    rows, count = crud.datasets(session, env_id, offset, limit)
    return Page(data=[_public(r, user) for r in rows], count=count)


def _public(row: Dataset, user: User) -> DatasetPublic:
    """The record as ``user`` may see it: labelers get no quality and no path
    (left unset, so the routes, which exclude unset fields, leave it out)."""
    out = DatasetPublic.model_validate(row)
    if blind.is_blind(user):
        seen = out.model_dump(exclude={"path"})
        seen["stats"] = blind.stats(out.stats)
        seen["provenance"] = blind.provenance(out.provenance)
        out = DatasetPublic.model_validate(seen)
    return out


@router.get(
    "/{dataset_id}", response_model=DatasetPublic, response_model_exclude_unset=True
)
def get_dataset(dataset_id: Id, session: SessionDep, user: Labeler) -> DatasetPublic:
    """One dataset with its statistics (labelers: without ground-truth quality)."""
    return _public(_get(session, dataset_id), user)


@router.get(
    "/{dataset_id}/summary",
    response_model=DatasetSummary,
    response_model_exclude_unset=True,
)
def dataset_summary(
    dataset_id: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
) -> DatasetSummary:
    """Lengths and returns, overall and per source; labelers get neither the
    sources (they name the demonstrators), nor the returns, nor confidence."""
    summary = summarize(read_dataset_file(_get(session, dataset_id), store, settings))
    hide = blind.is_blind(user)
    rets = np.asarray(summary.returns) if summary.returns else None
    returns = {}
    if not hide:
        returns = {
            "return_mean": None if rets is None else float(rets.mean()),
            "return_std": None if rets is None else float(rets.std()),
            "return_min": None if rets is None else float(rets.min()),
            "return_max": None if rets is None else float(rets.max()),
        }
    return DatasetSummary(
        trajectories=summary.trajectories,
        transitions=summary.transitions,
        length_min=summary.length_min,
        length_mean=summary.length_mean,
        length_max=summary.length_max,
        **returns,
        sources=[
            SourceSummary(
                name=g.name,
                trajectories=g.trajectories,
                transitions=g.transitions,
                mean_return=g.mean_return,
                mean_confidence=None if hide else g.mean_confidence,
            )
            for g in summary.groups
            if not hide
        ],
        confidence_mean=None if hide else summary.confidence_mean,
    )


@router.get(
    "/{dataset_id}/trajectories",
    response_model=Page[TrajectoryPublic],
    response_model_exclude_unset=True,
)
def list_trajectories(
    dataset_id: Id,
    session: SessionDep,
    user: Labeler,
    offset: Offset = 0,
    limit: Limit = 100,
) -> Page[TrajectoryPublic]:
    """The trajectory index of a dataset, in order (labelers: no returns)."""
    row = _get(session, dataset_id)
    rows = crud.trajectories(session, row.id, offset, limit)
    data = [TrajectoryPublic.model_validate(r) for r in rows]
    if blind.is_blind(user):
        data = [
            TrajectoryPublic.model_validate(
                {
                    **t.model_dump(exclude={"ret"}),
                    "confidence_mean": None,
                    "meta": blind.meta(t.meta),
                }
            )
            for t in data
        ]
    return Page(data=data, count=row.n_trajectories)


@router.get(
    "/{dataset_id}/trajectories/{index}",
    response_model=TrajectoryArrays,
    response_model_exclude_unset=True,
)
def trajectory_arrays(
    dataset_id: Id,
    index: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
    max_points: Annotated[int, Query(ge=2, le=100_000)] = 2000,
) -> TrajectoryArrays:
    """Per-step arrays of one trajectory, every k-th step when it is longer.

    Labelers get no ground-truth confidence and no rewards.
    """
    row = _get(session, dataset_id)
    traj = crud.trajectory(session, row.id, index)
    if traj is None:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"dataset {dataset_id} has no trajectory {index}"
        )
    data = read_dataset_file(row, store, settings)
    stride = max(1, -(-traj.length // max_points))
    rows = np.arange(traj.start, traj.start + traj.length, stride)

    def column(arr: np.ndarray | None) -> list[float] | None:
        if arr is None:
            return None
        return (
            np.asarray(arr, dtype=np.float64).reshape(len(data), -1)[rows, 0].tolist()
        )

    hide = blind.is_blind(user)
    return TrajectoryArrays(
        index=index,
        stride=stride,
        steps=(rows - traj.start).tolist(),
        obs=data.obs[rows].astype(np.float64).tolist(),
        acts=data.acts[rows].astype(np.float64).tolist(),
        **({} if hide else {"rews": column(data.rews)}),
        confidence=None if hide else column(data.confidence),
    )
