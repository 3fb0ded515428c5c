"""Deleting what was uploaded or recorded by mistake.

A dataset is deleted by its owner (or an admin) when no run trains or
trained on it; a recording dataset's last driven episode is deleted the same
way (only the last: the indices of the others, which label sets refer to,
never change). Refusals say why and what to do.
"""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, Response, status

from pcail.data import load_dataset
from pcail_service import crud
from pcail_service import datasets as registry
from pcail_service.deps import ArtifactsDep, Labeler, SessionDep, SettingsDep
from pcail_service.drive import recording_datasets
from pcail_service.models import Dataset, Role, User

router = APIRouter(prefix="/datasets", tags=["datasets"])


def _owned(
    session: SessionDep, dataset_id: int, user: User, *, driver: int | None = None
) -> Dataset:
    row = session.get(Dataset, dataset_id)
    if row is None:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"There is no dataset {dataset_id}."
        )
    if user.role != Role.admin and user.id not in (row.created_by_id, driver):
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            f"Only the owner of dataset {row.name!r} or an admin may delete from it.",
        )
    return row


def _unused(session: SessionDep, row: Dataset, what: str) -> None:
    runs = crud.runs_using_dataset(session, row.id, limit=6)
    if runs:
        shown = ", ".join(str(r) for r in runs[:5]) + (", ..." if len(runs) > 5 else "")
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"Cannot delete {what}: runs {shown} use dataset {row.name!r}. "
            "Delete those runs first.",
        )


@router.delete("/{dataset_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_dataset(
    dataset_id: int, store: ArtifactsDep, session: SessionDep, user: Labeler
) -> Response:
    """Delete a dataset, its label sets and its file (owner or admin, unused)."""
    row = _owned(session, dataset_id, user)
    _unused(session, row, f"dataset {row.name!r}")
    key = row.artifact_key
    session.delete(row)
    session.commit()
    if key and not crud.datasets_with_file(session, key):
        store.delete_prefix(key)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


@router.delete(
    "/{dataset_id}/trajectories/{index}", status_code=status.HTTP_204_NO_CONTENT
)
def delete_last_recorded_trajectory(
    dataset_id: int,
    index: int,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
) -> Response:
    """Delete the last driven episode of a recording dataset.

    Its driver, the dataset's owner or an admin may.
    """
    driver = crud.episode_driver(session, dataset_id, index)
    row = _owned(session, dataset_id, user, driver=driver)
    if not recording_datasets.is_recording(row):
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"Dataset {row.name!r} is not a recording: its trajectories are "
            "deleted only with the whole dataset.",
        )
    last = row.n_trajectories - 1
    if index != last:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"Only the last recorded episode (trajectory {last}) can be deleted: "
            "the others keep their numbers, which labels refer to.",
        )
    _unused(session, row, f"trajectory {index}")
    labeled = crud.labeled_segments(session, row.id, index)
    if labeled:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"Trajectory {index} has {labeled} labeled segments; delete them on "
            "the Labeling page first.",
        )
    current = load_dataset(
        registry.local_file(row, store, settings.work_root / "cache")
    )
    start = int(current.episode_starts[-1])
    kept = {
        name: getattr(current, name)[:start]
        for name in recording_datasets.ARRAYS
        if getattr(current, name) is not None
    }
    shorter = current.replace(
        episode_starts=current.episode_starts[:-1],
        traj_meta=tuple(current.traj_meta[:-1]),
        **kept,
    )
    values = recording_datasets._store_version(store, row.name, shorter)
    if not crud.replace_dataset_version(session, row, values):
        session.rollback()
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"Dataset {row.name!r} changed meanwhile (a new episode?); reload and "
            "try again.",
        )
    crud.delete_recorded_trajectory(session, row.id, index)
    session.commit()
    return Response(status_code=status.HTTP_204_NO_CONTENT)
