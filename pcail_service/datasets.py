"""Registering demonstration files: load, summarise, index trajectories."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from pcail.data import Dataset, DatasetError, load_dataset
from pcail_service import filecheck, models
from pcail_service.artifacts import ArtifactStore

DEFAULT_MAX_BYTES = 2**30
"""Largest expanded size of a dataset's arrays unless the caller says."""
MAX_STAT_DIMS = 128
"""Per-dimension statistics are kept for at most this many dimensions."""


def summarise(data: Dataset) -> dict[str, Any]:
    """Statistics shown with a dataset: per-dimension moments, returns, lengths."""
    lengths = data.episode_ends - data.episode_starts
    stats: dict[str, Any] = {
        "obs_mean": data.obs.mean(0)[:MAX_STAT_DIMS].tolist(),
        "obs_std": data.obs.std(0)[:MAX_STAT_DIMS].tolist(),
        "act_mean": data.acts.mean(0)[:MAX_STAT_DIMS].tolist(),
        "act_std": data.acts.std(0)[:MAX_STAT_DIMS].tolist(),
        "length_mean": float(lengths.mean()) if len(lengths) else 0.0,
        "has_next_obs": data.has_next_obs,
        "has_rews": data.rews is not None,
        "has_confidence": data.confidence is not None,
        "has_qpos": data.qpos is not None,
    }
    returns = _returns(data)
    if returns is not None:
        stats["return_mean"] = float(returns.mean())
        stats["return_std"] = float(returns.std())
    if data.confidence is not None:
        stats["confidence_mean"] = float(np.mean(data.confidence))
    return stats


def _returns(data: Dataset) -> np.ndarray | None:
    if data.rews is None or not data.structured:
        return None
    return np.add.reduceat(np.asarray(data.rews, dtype=np.float64), data.episode_starts)


def trajectory_rows(data: Dataset) -> list[dict[str, Any]]:
    """One ``trajectories`` row per trajectory (without the dataset id)."""
    returns = _returns(data)
    conf = None
    if data.confidence is not None:
        conf = np.add.reduceat(
            np.asarray(data.confidence, dtype=np.float64).reshape(len(data), -1)[:, 0],
            data.episode_starts,
        )
    rows = []
    lengths = data.episode_ends - data.episode_starts
    for i, (start, length) in enumerate(zip(data.episode_starts, lengths, strict=True)):
        rows.append(
            {
                "index": i,
                "start": int(start),
                "length": int(length),
                "ret": None if returns is None else float(returns[i]),
                "confidence_mean": None if conf is None else float(conf[i] / length),
                "meta": dict(data.traj_meta[i]) if data.traj_meta else {},
            }
        )
    return rows


def check_path(path: Path, roots: Sequence[Path]) -> Path:
    """A server path that is a file inside one of ``roots`` (symlinks resolved).

    A path outside the roots and one that is not there get the same answer,
    so nothing about the rest of the server's disk can be learnt.

    Returns:
        The resolved path.

    Raises:
        pcail.data.DatasetError: When ``path`` is not a file inside a root.
    """
    resolved = path.resolve()
    inside = any(resolved.is_relative_to(r.resolve()) for r in roots)
    if not inside or not resolved.is_file():
        raise DatasetError(
            f"{path}: no such file in the folders this server registers datasets "
            "from (PCAIL_DATASET_ROOTS); upload it instead"
        )
    return resolved


def register(
    session: Session,
    *,
    name: str,
    path: Path,
    env_id: str | None,
    source: str,
    artifact_key: str | None = None,
    user_id: int | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
    label: str | None = None,
) -> models.Dataset:
    """Check and load a file, add its ``datasets`` row and trajectory index.

    The file's headers are checked first (:mod:`pcail_service.filecheck`); nothing
    is added to the session on a refusal (not committed either way).

    Args:
        label: How error messages name the file (an upload's own name, never
            the server's temporary path); default the path.

    Raises:
        pcail.data.DatasetError: When the file cannot be read as demonstrations.
    """
    data = checked_load(path, env_id, max_bytes, label or str(path))
    row = models.Dataset(
        name=name,
        env_id=data.env_id,
        source=source,
        path=str(path),
        artifact_key=artifact_key,
        content_hash=data.content_hash(),
        n_transitions=len(data),
        n_trajectories=data.n_trajectories,
        obs_dim=data.obs_dim,
        act_dim=data.act_dim,
        structured=data.structured,
        stats=summarise(data),
        provenance=_jsonable(data.provenance),
        created_by_id=user_id,
    )
    session.add(row)
    session.flush()
    session.bulk_insert_mappings(
        models.Trajectory,
        [{"dataset_id": row.id, **r} for r in trajectory_rows(data)],
    )
    return row


def checked_load(path: Path, env_id: str | None, max_bytes: int, label: str) -> Dataset:
    """The dataset in ``path`` after its headers passed the checks.

    Raises:
        pcail.data.DatasetError: Naming ``label``, never the server's path.
    """
    try:
        filecheck.check_file(path, max_bytes, label)
        return load_dataset(path, env_id)
    except DatasetError as exc:
        raise DatasetError(str(exc).replace(str(path), label)) from exc
    except (KeyError, TypeError, ValueError, OSError) as exc:
        raise DatasetError(f"{label}: not a readable demonstration file") from exc


def _jsonable(value: Any) -> Any:
    """Provenance as plain JSON (numpy scalars and paths become numbers/strings)."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def local_file(row: models.Dataset, store: ArtifactStore, cache_dir: Path) -> Path:
    """A readable local copy of a dataset's file (fetched from the store if need be).

    Raises:
        FileNotFoundError: When neither the path nor the artifact exists.
    """
    path = Path(row.path)
    if path.is_file():
        return path
    if row.artifact_key is None:
        raise FileNotFoundError(row.path)
    dest = cache_dir / row.artifact_key
    return dest if dest.is_file() else store.fetch(row.artifact_key, dest)


@lru_cache(maxsize=8)
def _cached(path: str, env_id: str, mtime: float) -> Dataset:
    return load_dataset(path, env_id)


def load_cached(path: Path, env_id: str) -> Dataset:
    """A dataset file kept in memory for repeated trajectory reads."""
    return _cached(str(path), env_id, path.stat().st_mtime)
