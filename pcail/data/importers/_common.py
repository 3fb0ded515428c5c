"""Helpers shared by the importers of public files."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np

from pcail.data.dataset import DatasetError
from pcail.data.env_ids import (
    ANT_V2_OBS_DIM,
    ENV_DIMS,
    env_dims,
    env_family,
    env_id_in_name,
    modern_env_id,
)


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes (recorded in provenance)."""
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def resolve_env_id(path: Path, given: str | None) -> tuple[str, str | None]:
    """The task of a public file: from its name, checked against ``given``.

    Args:
        path: The file; its name may carry an id such as ``Hopper-v2``.
        given: The id the caller asked for, or None.

    Returns:
        ``(env_id, original)``: the modern id to use and the id written in the
        file name (None when the name has none).

    Raises:
        DatasetError: When neither gives an id, or they name different tasks.
    """
    original = env_id_in_name(path.name)
    if original is None and given is None:
        raise DatasetError(
            f"{path}: the file name names no environment (such as Hopper-v2); "
            "pass env_id"
        )
    if (
        original is not None
        and given is not None
        and env_family(original) != env_family(given)
    ):
        raise DatasetError(f"{path}: the file holds {original} data, not {given}")
    env_id = given if given is not None else modern_env_id(str(original))
    return env_id, original


def split_rows(
    raw: np.ndarray, env_id: str, path: Path
) -> tuple[np.ndarray, np.ndarray]:
    """Split ``[obs | act]`` rows into float32 ``obs`` and ``acts``.

    Ant rows recorded on Ant-v2 (111-wide observations) keep the first 27
    observation entries (Ant-v5 without contact forces).

    Raises:
        DatasetError: When the task is unknown or the rows have another width.
    """
    if raw.ndim != 2:
        raise DatasetError(f"{path}: expected a 2-D array of rows, got {raw.shape}")
    dims = env_dims(env_id)
    if dims is None:
        raise DatasetError(
            f"{path}: cannot split rows for {env_id}; known: {', '.join(ENV_DIMS)}"
        )
    obs_dim, act_dim = dims
    width = raw.shape[1]
    ant_v2 = env_family(env_id) == "Ant" and width == ANT_V2_OBS_DIM + act_dim
    if not ant_v2 and width != obs_dim + act_dim:
        raise DatasetError(
            f"{path}: rows are {width} wide, expected obs({obs_dim}) + "
            f"act({act_dim}) = {obs_dim + act_dim} for {env_id}"
        )
    obs, acts = raw[:, :obs_dim], raw[:, width - act_dim :]
    return obs.astype(np.float32), acts.astype(np.float32)


def conf_path(path: Path) -> Path:
    """The confidence file beside a data file: ``X.npy`` -> ``X_conf.npy``."""
    return path.with_name(f"{path.stem}_conf.npy")


def read_confidence(path: Path, n_rows: int) -> np.ndarray | None:
    """Per-row confidence from the ``*_conf.npy`` file beside ``path``.

    Returns:
        Shape ``(n_rows,)`` float64, or None when there is no such file.

    Raises:
        DatasetError: When the file has another length or values outside [0, 1].
    """
    conf_file = conf_path(path)
    if not conf_file.is_file():
        return None
    conf = np.load(conf_file, allow_pickle=False).astype(np.float64).reshape(-1)
    if len(conf) != n_rows:
        raise DatasetError(
            f"{conf_file}: {len(conf)} confidence values for {n_rows} rows in "
            f"{path.name}"
        )
    if not np.all((conf >= 0.0) & (conf <= 1.0)):
        raise DatasetError(f"{conf_file}: confidence values must lie in [0, 1]")
    return conf


def load_npy(path: Path) -> np.ndarray:
    """A plain numeric ``.npy`` array (no pickles)."""
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise DatasetError(f"{path}: not a numeric .npy array ({exc})") from exc


def provenance(
    path: Path, source: str, env_id: str, original: str | None, **extra: Any
) -> dict[str, Any]:
    """The provenance record of an imported public file."""
    conf_file = conf_path(path)
    return {
        "source": source,
        "source_file": str(path.resolve()),
        "source_sha256": file_sha256(path),
        "confidence_file": str(conf_file.resolve()) if conf_file.is_file() else None,
        "env_id": env_id,
        "original_env_id": original,
        **extra,
    }
