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
