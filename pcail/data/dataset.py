"""The project's one demonstration format.

A :class:`Dataset` holds transitions in trajectory order as flat arrays of
length ``N`` plus ``episode_starts`` (the index where each trajectory begins).
Datasets made of bare state-action pairs (the 2IWIL files) have no trajectory
structure: every row is its own length-1 trajectory and ``structured`` is
False, so no method may use consecutive steps.

Optional per-step arrays: ``next_obs`` (NaN rows where unknown, e.g. the last
step of an in-order file), ``rews``, ``terminals`` (true terminations, not
truncations), ``confidence`` (ground truth in [0, 1]; used only to simulate
labels and score estimators, never read by a training method), ``qpos`` and
``qvel`` (MuJoCo state for replay), ``labels`` (a user's own per-step labels
in [0, 1], NaN unlabeled; a run reads them unless it is given a label file).
``traj_meta`` holds one dict per trajectory
(operator, episode index, skill, source file...), ``provenance`` one dict for
the whole set (source, env id, generator and parameters).

Files are ``.npz`` with the arrays plus a JSON ``meta`` entry.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

OPTIONAL_ARRAYS = (
    "next_obs",
    "rews",
    "terminals",
    "confidence",
    "qpos",
    "qvel",
    "labels",
)
FORMAT_VERSION = 1


class DatasetError(ValueError):
    """A dataset file or array that does not satisfy the format."""


@dataclasses.dataclass(frozen=True, eq=False)
class Dataset:
    """Demonstrations as flat arrays in trajectory order (see module docstring)."""

    obs: np.ndarray
    acts: np.ndarray
    episode_starts: np.ndarray
    env_id: str
    structured: bool = True
    next_obs: np.ndarray | None = None
    rews: np.ndarray | None = None
    terminals: np.ndarray | None = None
    confidence: np.ndarray | None = None
    qpos: np.ndarray | None = None
    qvel: np.ndarray | None = None
    labels: np.ndarray | None = None
    traj_meta: tuple[dict[str, Any], ...] = ()
    provenance: dict[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.obs)
        if self.obs.ndim != 2 or self.acts.ndim != 2:
            raise DatasetError(
                f"obs and acts must be 2-D, got {self.obs.shape} and {self.acts.shape}"
            )
        if len(self.acts) != n:
            raise DatasetError(f"obs has {n} rows but acts has {len(self.acts)}")
        starts = np.asarray(self.episode_starts, dtype=np.int64)
        if n and (len(starts) == 0 or starts[0] != 0):
            raise DatasetError("episode_starts must begin with 0")
        if np.any(np.diff(starts) <= 0) or (len(starts) and starts[-1] >= max(n, 1)):
            raise DatasetError("episode_starts must be strictly increasing below N")
        object.__setattr__(self, "episode_starts", starts)
        for name in OPTIONAL_ARRAYS:
            arr = getattr(self, name)
            if arr is not None and len(arr) != n:
                raise DatasetError(f"{name} has {len(arr)} rows, expected {n}")
        if self.traj_meta and len(self.traj_meta) != len(starts):
            raise DatasetError(
                f"traj_meta has {len(self.traj_meta)} entries for {len(starts)} "
                "trajectories"
            )

    # -- shape ---------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.obs)

    @property
    def n_trajectories(self) -> int:
        return len(self.episode_starts)

    @property
    def obs_dim(self) -> int:
        return int(self.obs.shape[1])

    @property
    def act_dim(self) -> int:
        return int(self.acts.shape[1])

    @property
    def episode_ends(self) -> np.ndarray:
        """Exclusive end index of each trajectory."""
        return np.append(self.episode_starts[1:], len(self)).astype(np.int64)

    @property
    def traj_index(self) -> np.ndarray:
        """Trajectory number of every row, shape (N,)."""
        lengths = self.episode_ends - self.episode_starts
        return np.repeat(np.arange(self.n_trajectories), lengths)

    def trajectory_slices(self) -> Iterator[slice]:
        for start, end in zip(self.episode_starts, self.episode_ends, strict=True):
            yield slice(int(start), int(end))

    def consecutive_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """Index pairs ``(t, t+1)`` inside one trajectory (empty if unstructured)."""
        if not self.structured or len(self) < 2:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty
        first = np.arange(len(self) - 1)
        same = self.traj_index[:-1] == self.traj_index[1:]
        return first[same], first[same] + 1

    @property
    def has_next_obs(self) -> bool:
        return self.next_obs is not None and bool(np.isfinite(self.next_obs).any())

    def content_hash(self) -> str:
        """SHA-256 over the arrays (not the provenance), stable across saves."""
        digest = hashlib.sha256()
        digest.update(self.env_id.encode())
        for name in ("obs", "acts", "episode_starts", *OPTIONAL_ARRAYS):
            arr = getattr(self, name)
            if arr is None:
                continue
            arr = np.ascontiguousarray(arr)
            digest.update(name.encode())
            digest.update(str(arr.dtype).encode() + str(arr.shape).encode())
            digest.update(arr.tobytes())
        return digest.hexdigest()

    # -- persistence ---------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {
            name: getattr(self, name)
            for name in ("obs", "acts", "episode_starts", *OPTIONAL_ARRAYS)
            if getattr(self, name) is not None
        }
        meta = {
            "format_version": FORMAT_VERSION,
            "env_id": self.env_id,
            "structured": self.structured,
            "traj_meta": list(self.traj_meta),
            "provenance": self.provenance,
        }
        with path.open("wb") as fh:
            np.savez_compressed(fh, meta=np.array(json.dumps(meta)), **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Dataset:
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as npz:
                meta = json.loads(str(npz["meta"]))
                arrays = {k: npz[k] for k in npz.files if k != "meta"}
        except (OSError, KeyError, ValueError) as exc:
            raise DatasetError(f"{path}: not a pcail dataset file ({exc})") from exc
        if meta.get("format_version") != FORMAT_VERSION:
            raise DatasetError(
                f"{path}: format version {meta.get('format_version')}, "
                f"expected {FORMAT_VERSION}"
            )
        return cls(
            env_id=meta["env_id"],
            structured=bool(meta["structured"]),
            traj_meta=tuple(meta.get("traj_meta", ())),
            provenance=dict(meta.get("provenance", {})),
            **arrays,
        )

    def replace(self, **changes: Any) -> Dataset:
        return dataclasses.replace(self, **changes)


def next_obs_from_order(obs: np.ndarray, episode_starts: np.ndarray) -> np.ndarray:
    """``next_obs[t] = obs[t+1]`` inside each trajectory, NaN on each last step."""
    next_obs = np.full_like(obs, np.nan, dtype=np.float32)
    next_obs[:-1] = obs[1:]
    ends = np.append(np.asarray(episode_starts)[1:], len(obs)) - 1
    next_obs[ends] = np.nan
    return next_obs
