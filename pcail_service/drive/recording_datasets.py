"""Recording datasets: driven episodes appended as new, immutable file versions.

A recording dataset (``source = "drive"``) is an ordinary registered dataset
in the project's format (:class:`pcail.data.Dataset`), created empty by
:func:`create_recording_dataset`. Storing an episode
(:func:`append_episode`) never rewrites a file: it loads the current version,
appends the trajectory, saves the result as a new artifact
``datasets/<hash16>/<name>.npz`` and points the ``datasets`` row at it (path,
content hash, counts, statistics), adding the trajectory's index row and the
``drive_episodes`` row in the same transaction. So

- existing trajectory indices never change (label sets stay valid), and the
  new trajectory shows in ``GET /datasets/{id}/trajectories`` at once;
- a run that was created before keeps training on exactly the version it was
  given (its config holds that version's path), and a new run gets the newest;
- two writers of one dataset (drivers on several API processes) cannot lose
  each other's episodes: the row is updated only if its content hash is still
  the one the new version was built on, and otherwise the append is redone on
  the newer version.

A version that no run refers to (no run's config names its path) is
deleted from the artifact store as soon as a newer one replaces it, so the
store holds the newest version plus those that runs trained on, not one
copy per episode. Each append reads and writes the whole file (compressed):
fine for human-sized sets (hundreds of episodes, a few MB). The size of the
newest version is in the dataset's ``stats["file_bytes"]``.
"""

from __future__ import annotations

import contextlib
import logging
import re
import tempfile
import threading
from pathlib import Path
from typing import Any

import numpy as np
from sqlalchemy import select, update
from sqlalchemy.orm import Session

from pcail.data import Dataset, load_dataset
from pcail_service import datasets as registry
from pcail_service import models
from pcail_service.artifacts import ArtifactStore
from pcail_service.drive.episode import DrivenEpisode, RecordedEpisode

log = logging.getLogger(__name__)
SOURCE = "drive"
"""``datasets.source`` of recording datasets."""
ARRAYS = ("obs", "next_obs", "acts", "rews", "terminals", "qpos")
"""The per-step arrays of a recorded trajectory."""
APPEND_ATTEMPTS = 5
"""Tries of one append when other writers keep getting in first."""
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")
_LOCK = threading.Lock()
"""Appends of this process one at a time (other processes: the hash check)."""


class StaleVersion(RuntimeError):
    """The dataset changed while an append was being built on it."""


def is_recording(row: models.Dataset) -> bool:
    """Whether driven episodes may be appended to this dataset."""
    return row.source == SOURCE


def empty_dataset(env_id: str, created_by: str) -> Dataset:
    """A recording dataset with no trajectory yet."""
    obs_dim, act_dim = DrivenEpisode.obs_dim, DrivenEpisode.act_dim
    return Dataset(
        obs=np.zeros((0, obs_dim), np.float32),
        acts=np.zeros((0, act_dim), np.float32),
        next_obs=np.zeros((0, obs_dim), np.float32),
        rews=np.zeros(0, np.float32),
        terminals=np.zeros(0, bool),
        qpos=np.zeros((0, 3)),
        episode_starts=np.zeros(0, np.int64),
        env_id=env_id,
        provenance={
            "source": "human-operators",
            "env_id": env_id,
            "recorder": "pcail_service.drive (the Drive page)",
            "created_by": created_by,
        },
    )


def create_recording_dataset(
    session: Session,
    store: ArtifactStore,
    *,
    name: str,
    env_id: str,
    user: models.User,
) -> models.Dataset:
    """Add an empty recording dataset (flushed, not committed)."""
    data = empty_dataset(env_id, user.email)
    row = models.Dataset(
        name=name,
        source=SOURCE,
        structured=True,
        created_by_id=user.id,
        **_store_version(store, name, data),
    )
    session.add(row)
    session.flush()
    return row


def append_episode(
    session: Session,
    store: ArtifactStore,
    cache_dir: Path,
    *,
    dataset_id: int,
    meta: dict[str, Any],
    episode: RecordedEpisode,
    episode_row: models.DriveEpisode,
) -> int:
    """Store one episode as the dataset's next trajectory (committed).

    Args:
        session: a session of its own (this commits).
        store: where dataset versions are kept.
        cache_dir: local copies of non-local artifacts.
        dataset_id: the recording dataset.
        meta: the trajectory's ``traj_meta`` entry (operator, session...).
        episode: the recorded episode (at least one step).
        episode_row: its ``drive_episodes`` row, added in the same transaction
            with its ``trajectory`` set.

    Returns:
        The new trajectory's index.

    Raises:
        StaleVersion: when other writers won every one of the attempts.
    """
    with _LOCK:
        for _ in range(APPEND_ATTEMPTS):
            row = session.get(models.Dataset, dataset_id, populate_existing=True)
            if row is None:
                raise LookupError(f"no dataset {dataset_id}")
            old_key, old_path = row.artifact_key, row.path
            current = load_dataset(registry.local_file(row, store, cache_dir))
            index = current.n_trajectories
            grown = _appended(current, episode, meta)
            values = _store_version(store, row.name, grown)
            done = session.execute(
                update(models.Dataset)
                .where(
                    models.Dataset.id == row.id,
                    models.Dataset.content_hash == row.content_hash,
                )
                .values(**values)
            )
            if done.rowcount != 1:  # type: ignore[attr-defined]
                session.rollback()
                continue
            session.add(
                models.Trajectory(
                    dataset_id=row.id,
                    index=index,
                    start=len(current),
                    length=episode.steps,
                    ret=episode.summary["return"],
                    confidence_mean=None,
                    meta=meta,
                )
            )
            episode_row.trajectory = index
            session.add(episode_row)
            session.commit()
            prune_version(session, store, cache_dir, dataset_id, old_key, old_path)
            return index
    raise StaleVersion(f"dataset {dataset_id} kept changing; episode not appended")


def prune_version(
    session: Session,
    store: ArtifactStore,
    cache_dir: Path,
    dataset_id: int,
    key: str | None,
    path: str,
) -> bool:
    """Delete a replaced version when no run and no dataset refers to it.

    Returns:
        Whether it was deleted.
    """
    if key is None:
        return False
    runs = session.scalars(
        select(models.Run.config).where(models.Run.dataset_id == dataset_id)
    ).all()
    if any(isinstance(c, dict) and c.get("dataset") == path for c in runs):
        return False
    if session.scalar(
        select(models.Dataset.id).where(models.Dataset.artifact_key == key)
    ):
        return False
    local = store.local_dir(key)
    if local is not None:
        local.unlink(missing_ok=True)
        with contextlib.suppress(OSError):
            local.parent.rmdir()  # its folder, once empty
    else:
        store.delete_prefix(key)
    (cache_dir / key).unlink(missing_ok=True)
    log.info("recording version %s pruned (no run uses it)", key)
    return True


def _appended(
    current: Dataset, episode: RecordedEpisode, meta: dict[str, Any]
) -> Dataset:
    arrays = {
        name: np.concatenate(
            [
                getattr(current, name),
                episode.arrays[name].astype(getattr(current, name).dtype),
            ]
        )
        for name in ARRAYS
    }
    return current.replace(
        episode_starts=np.append(current.episode_starts, len(current)),
        traj_meta=(*current.traj_meta, meta),
        **arrays,
    )


def _store_version(store: ArtifactStore, name: str, data: Dataset) -> dict[str, Any]:
    """Save ``data`` as a new artifact; the ``datasets`` columns that describe it."""
    content_hash = data.content_hash()
    key = f"datasets/{content_hash[:16]}/{_SAFE.sub('_', name)}.npz"
    with tempfile.TemporaryDirectory() as tmp:
        path = data.save(Path(tmp) / "version.npz")
        size = path.stat().st_size
        store.put_file(key, path)
    local = store.local_dir(key)
    stats = registry.summarise(data) if len(data) else {"length_mean": 0.0}
    stats["file_bytes"] = size
    return {
        "env_id": data.env_id,
        "path": str(local) if local is not None else f"artifact:{key}",
        "artifact_key": key,
        "content_hash": content_hash,
        "n_transitions": len(data),
        "n_trajectories": data.n_trajectories,
        "obs_dim": data.obs_dim,
        "act_dim": data.act_dim,
        "stats": stats,
        "provenance": data.provenance,
    }
