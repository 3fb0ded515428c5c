"""PN-GAIL's ``Pendulum-v1_mixture.npy`` (QiangLiuT/PN-GAIL).

Rows ``[obs(3) | act(1)]`` float32: five 200-step trajectories in order, one
optimal and four sub-optimal. The stored action is half the applied torque,
so actions are multiplied by 2. Rewards are recomputed with Pendulum-v1's
reward from each row (the observation before the step and the action);
``qpos`` (the angle) and ``qvel`` (the angular velocity) come from the
observation. Pendulum never terminates, so every terminal flag is False.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order
from pcail.data.env_ids import env_family, max_episode_steps
from pcail.data.importers._common import (
    load_npy,
    provenance,
    read_confidence,
    resolve_env_id,
    split_rows,
)

SOURCE = "pn-gail"
ACTION_SCALE = 2.0
"""Stored action x ACTION_SCALE = Pendulum-v1 torque."""
MAX_TORQUE = 2.0


def pendulum_reward(obs: np.ndarray, acts: np.ndarray) -> np.ndarray:
    """Pendulum-v1's reward of each step from ``(cos, sin, thdot)`` and torque.

    ``-(theta^2 + 0.1 thdot^2 + 0.001 u^2)`` with theta in [-pi, pi) and u
    clipped to the torque limit, as gymnasium computes it.
    """
    theta = np.arctan2(obs[:, 1], obs[:, 0]).astype(np.float64)
    thdot = obs[:, 2].astype(np.float64)
    torque = np.clip(acts[:, 0].astype(np.float64), -MAX_TORQUE, MAX_TORQUE)
    return -(theta**2 + 0.1 * thdot**2 + 0.001 * torque**2)


def is_pendulum_file(path: Path, env_id: str | None) -> bool:
    """True when a ``*_mixture.npy`` file is PN-GAIL's Pendulum data."""
    name_env, _ = resolve_env_id(path, env_id)
    return env_family(name_env) == "Pendulum"


def load(path: Path, env_id: str | None = None) -> Dataset:
    """Import PN-GAIL's Pendulum mixture (and its confidence file).

    Args:
        path: The ``Pendulum-v1_mixture.npy`` file.
        env_id: The task; must be Pendulum.

    Returns:
        Five trajectories of 200 steps with rewards, next observations,
        ``qpos``/``qvel`` and per-step confidence.
    """
    env_id, original = resolve_env_id(path, env_id)
    raw = load_npy(path)
    obs, acts = split_rows(raw, env_id, path)
    acts = acts * np.float32(ACTION_SCALE)
    horizon = max_episode_steps(env_id)
    if len(obs) == 0 or len(obs) % horizon:
        raise DatasetError(
            f"{path}: {len(obs)} rows, expected whole {horizon}-step trajectories"
        )
    starts = np.arange(0, len(obs), horizon, dtype=np.int64)
    return Dataset(
        obs=obs,
        acts=acts,
        episode_starts=starts,
        env_id=env_id,
        next_obs=next_obs_from_order(obs, starts),
        rews=pendulum_reward(obs, acts),
        terminals=np.zeros(len(obs), dtype=bool),
        confidence=read_confidence(path, len(obs)),
        qpos=np.arctan2(obs[:, 1:2], obs[:, 0:1]).astype(np.float64),
        qvel=obs[:, 2:3].astype(np.float64),
        traj_meta=tuple({"trajectory": k} for k in range(len(starts))),
        provenance=provenance(
            path,
            SOURCE,
            env_id,
            original,
            action_scale=ACTION_SCALE,
            rews="recomputed with Pendulum-v1's reward from obs and acts",
        ),
    )
