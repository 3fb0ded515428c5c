"""UID's HDF5 trajectory files (yunke-wang/UID, folder imitation_data/).

Datasets ``expert_states`` (T x obs), ``expert_actions`` (T x act),
``expert_rewards`` (T), ``expert_masks`` (T; 0 marks the last step of an
episode) and ``expert_source_path`` (the policy checkpoint). Trajectories are
in order with true rewards. An episode shorter than the time limit ended by
termination, so its last step is terminal; full-length ones were truncated.
Ant states (Ant-v2, 111 wide) keep their first 27 entries.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order
from pcail.data.env_ids import max_episode_steps
from pcail.data.importers._common import provenance, resolve_env_id, split_rows

SOURCE = "uid"
REQUIRED = ("expert_states", "expert_actions", "expert_rewards", "expert_masks")


def _read(path: Path) -> dict[str, np.ndarray | str]:
    import h5py

    try:
        with h5py.File(path, "r") as h5:
            missing = [name for name in REQUIRED if name not in h5]
            if missing:
                raise DatasetError(
                    f"{path}: not a UID trajectory file: missing HDF5 datasets "
                    f"{', '.join(missing)} (expected {', '.join(REQUIRED)})"
                )
            data: dict[str, np.ndarray | str] = {n: h5[n][()] for n in REQUIRED}
            source = h5["expert_source_path"][()] if "expert_source_path" in h5 else b""
    except OSError as exc:
        raise DatasetError(f"{path}: not a readable HDF5 file ({exc})") from exc
    data["expert_source_path"] = (
        source.decode() if isinstance(source, bytes) else str(source)
    )
    return data


def load(path: Path, env_id: str | None = None) -> Dataset:
    """Import one UID HDF5 file.

    Args:
        path: A ``*.h5`` file such as ``HalfCheetah-v2_TRAJ-N1000_t1.h5``.
        env_id: The task; defaults to the file name's id at v5.

    Returns:
        Structured trajectories with rewards, next observations and terminals.
    """
    env_id, original = resolve_env_id(path, env_id)
    data = _read(path)
    states = np.asarray(data["expert_states"])
    actions = np.asarray(data["expert_actions"])
    if len(states) != len(actions):
        raise DatasetError(
            f"{path}: expert_states has {len(states)} rows, expert_actions "
            f"{len(actions)}"
        )
    obs, acts = split_rows(np.concatenate([states, actions], axis=1), env_id, path)
    masks = np.asarray(data["expert_masks"]).reshape(-1)
    rews = np.asarray(data["expert_rewards"], dtype=np.float64).reshape(-1)
    ends = np.flatnonzero(masks == 0)
    starts = np.concatenate([[0], ends[:-1] + 1 if len(ends) else []])
    if len(ends) and ends[-1] != len(obs) - 1:
        starts = np.append(starts, ends[-1] + 1)
    starts = starts.astype(np.int64)
    lengths = np.diff(np.append(starts, len(obs)))
    terminals = np.zeros(len(obs), dtype=bool)
    last = starts + lengths - 1
    ended = masks[last] == 0
    terminals[last[ended & (lengths < max_episode_steps(env_id))]] = True
    setting = path.stem.rsplit("_", 1)[-1]
    policy = str(data["expert_source_path"])
    return Dataset(
        obs=obs,
        acts=acts,
        episode_starts=starts,
        env_id=env_id,
        next_obs=next_obs_from_order(obs, starts),
        rews=rews,
        terminals=terminals,
        traj_meta=tuple(
            {"demonstrator": setting, "episode": k, "policy": policy}
            for k in range(len(starts))
        ),
        provenance=provenance(path, SOURCE, env_id, original, setting=setting),
    )


def load_progression(paths: list[Path], env_id: str | None = None) -> Dataset:
    """UID's D1 files of one task as one dataset, in the order given.

    Each file holds the episodes of one policy taken at a point of its
    training (``t1`` earliest). Every step's confidence is its file's mean
    episode return put on [0, 1] across the files, lowest 0 and highest 1:
    ``c = (R_file - min R) / (max R - min R)``. With the D1 Ant files (mean
    returns about -33 / 1062 / 1560 / 1788) that is 0 / 0.60 / 0.87 / 1.

    Raises:
        DatasetError: When fewer than two files are given or their mean
            returns are all equal.
    """
    if len(paths) < 2:
        raise DatasetError(f"a UID progression needs two files or more, got {paths}")
    parts = [load(Path(p), env_id) for p in paths]
    means = np.array(
        [np.mean(np.add.reduceat(d.rews, d.episode_starts)) for d in parts]  # type: ignore[arg-type]
    )
    span = float(means.max() - means.min())
    if span <= 0:
        raise DatasetError(f"{paths}: every file has the same mean return")
    conf = (means - means.min()) / span
    offsets = np.cumsum([0] + [len(d) for d in parts[:-1]])

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(d, name) for d in parts])

    return Dataset(
        obs=cat("obs"),
        acts=cat("acts"),
        episode_starts=np.concatenate(
            [d.episode_starts + off for d, off in zip(parts, offsets, strict=True)]
        ),
        env_id=parts[0].env_id,
        next_obs=cat("next_obs"),
        rews=cat("rews"),
        terminals=cat("terminals"),
        confidence=np.concatenate(
            [
                np.full(len(d), c, dtype=np.float32)
                for d, c in zip(parts, conf, strict=True)
            ]
        ),
        traj_meta=tuple(
            {**meta, "file_mean_return": float(m), "confidence": float(c)}
            for d, m, c in zip(parts, means, conf, strict=True)
            for meta in d.traj_meta
        ),
        provenance={
            "source": SOURCE,
            "env_id": parts[0].env_id,
            "files": [str(p) for p in paths],
            "confidence": "file mean return on [0, 1] across the files",
            "file_mean_returns": [float(m) for m in means],
        },
    )
