"""The default USV demonstrations: simulated operators who learn as they go.

:func:`generate_operator_dataset` emulates the paper's 200 human
demonstrations. Trajectory ``k`` (collection order) is operator
``k mod n_operators``'s episode ``k div n_operators``, so every operator
improves along its own episodes and the set as a whole improves over time.
Each trajectory has its own generator, child ``k + 1`` of
``SeedSequence(seed)`` (child 0 draws the operators), which draws its scene,
the operator's skill jitter (std 0.03), its route and its thumb noise; a
trajectory is therefore the same whatever ``n_trajectories`` is. All
trajectories are driven together in one :class:`~pcail.envs.usv.batched.BatchedUSV`,
the simulator of ``pcail/USVRecon-v0``, so each one replays exactly in
``USVReconEnv(layout=traj_meta[k]["layout"])`` with its actions.

The per-step ``confidence`` is the operator's skill in that episode. With the
defaults the set is calibrated to the paper's human figures (success 62 %,
path efficiency 1.48, safety 82 %); ``tests/pcail/envs/test_usv_operators.py``
measures it.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from pcail.data.dataset import Dataset
from pcail.envs import USV_ENV_ID
from pcail.envs.usv.batched import BatchedUSV, TaskParams
from pcail.envs.usv.layout import Layout, LayoutParams, sample_layout
from pcail.envs.usv.operators import (
    Helm,
    OperatorPopulation,
    OperatorProfile,
    plan_operator_route,
)

SKILL_JITTER = 0.03
"""Std of an operator's day-to-day skill around its learning curve."""
FINAL_KEYS = (
    "success",
    "collision",
    "path_length",
    "straight_line_distance",
    "min_clearance",
)
"""Entries of the last step's ``info`` copied into each ``traj_meta``."""


def generate_operator_dataset(
    n_trajectories: int = 200, n_operators: int = 5, seed: int = 0
) -> Dataset:
    """Demonstrations of simulated operators (see module docstring).

    Args:
        n_trajectories: trajectories in collection order.
        n_operators: operators taking turns.
        seed: root of all randomness.

    Returns:
        The dataset; ``traj_meta[k]`` holds ``operator``, ``episode``, ``skill``,
        ``outcome`` ("success", "collision" or "timeout"), the final step's
        ``success``, ``collision``, ``path_length``, ``straight_line_distance``
        and ``min_clearance``, the ``final_pose`` and the ``layout``;
        ``qpos[t]`` is the pose ``(x, y, heading)`` at ``obs[t]``.
    """
    if n_trajectories < 1 or n_operators < 1:
        raise ValueError("n_trajectories and n_operators must be >= 1")
    task = TaskParams()
    children = np.random.SeedSequence(seed).spawn(n_trajectories + 1)
    population = OperatorPopulation.sample(
        np.random.default_rng(children[0]), n_operators
    )
    meta: list[dict[str, Any]] = []
    layouts, routes, profiles, noise = [], [], [], []
    for k in range(n_trajectories):
        rng = np.random.default_rng(children[k + 1])
        operator, episode = k % n_operators, k // n_operators
        layout = sample_layout(rng, LayoutParams())
        skill = (
            population.skill(operator, episode) + SKILL_JITTER * rng.standard_normal()
        )
        profile = OperatorProfile.from_skill(skill)
        layouts.append(layout)
        profiles.append(profile)
        routes.append(plan_operator_route(layout, profile, rng))
        noise.append(rng.standard_normal((task.max_steps, 2)))
        meta.append({"operator": operator, "episode": episode, "skill": profile.skill})
    rollout = _drive(
        layouts, Helm(routes, profiles, np.stack(noise), task.control_period), task
    )
    dataset = _assemble(rollout, layouts, meta)
    provenance = {
        "source": "simulated-operators",
        "env_id": USV_ENV_ID,
        "generator": f"{__name__}.generate_operator_dataset",
        "parameters": {
            "n_trajectories": n_trajectories,
            "n_operators": n_operators,
            "seed": seed,
        },
        "content_hash": dataset.content_hash(),
    }
    return dataset.replace(provenance=provenance)


@dataclasses.dataclass(frozen=True)
class _Rollout:
    """Boats driven together: per-step arrays with time first, then boat."""

    obs: np.ndarray
    """(T + 1, B, obs_dim) observations, the first after reset."""
    acts: np.ndarray
    """(T, B, 2) commands as recorded (float32, also what the boats got)."""
    rews: np.ndarray
    """(T, B) rewards."""
    terminals: np.ndarray
    """(T, B) success or collision."""
    poses: np.ndarray
    """(T + 1, B, 3) poses, ``poses[t]`` at ``obs[t]``."""
    lengths: np.ndarray
    """(B,) steps of each boat's episode."""
    finals: list[dict[str, Any]]
    """Each boat's last step ``info``."""

    def trajectory(self, boat: int) -> dict[str, np.ndarray]:
        """The dataset arrays of one boat's episode."""
        n = int(self.lengths[boat])
        return {
            "obs": self.obs[:n, boat],
            "next_obs": self.obs[1 : n + 1, boat],
            "acts": self.acts[:n, boat],
            "rews": self.rews[:n, boat],
            "terminals": self.terminals[:n, boat],
            "qpos": self.poses[:n, boat],
        }


def _drive(layouts: list[Layout], helm: Helm, task: TaskParams) -> _Rollout:
    """Run every boat until its episode ends."""
    n_boats, horizon = len(layouts), task.max_steps
    sim = BatchedUSV(n_boats, task)
    obs = np.zeros((horizon + 1, n_boats, task.obs_dim), dtype=np.float32)
    obs[0] = sim.reset(np.arange(n_boats), layouts)
    acts = np.zeros((horizon, n_boats, 2), dtype=np.float32)
    rews = np.zeros((horizon, n_boats), dtype=np.float32)
    terminals = np.zeros((horizon, n_boats), dtype=bool)
    poses = np.zeros((horizon + 1, n_boats, 3))
    poses[0] = sim.pose
    lengths = np.zeros(n_boats, dtype=np.int64)
    finals: list[dict[str, Any]] = [{} for _ in range(n_boats)]
    for t in range(horizon):
        acts[t] = helm.act(sim.pose, sim.nu_r[:, 2])
        step = sim.step(acts[t])
        obs[t + 1], poses[t + 1] = step.obs, step.pose
        rews[t], terminals[t] = step.rews, step.terminated
        for i in np.flatnonzero((lengths == 0) & (step.terminated | step.truncated)):
            lengths[i] = t + 1
            finals[i] = step.info(int(i))
        if lengths.all():
            break
    return _Rollout(obs, acts, rews, terminals, poses, lengths, finals)


def _outcome(final: dict[str, Any]) -> str:
    if final["success"]:
        return "success"
    return "collision" if final["collision"] else "timeout"


def _assemble(
    rollout: _Rollout, layouts: list[Layout], meta: list[dict[str, Any]]
) -> Dataset:
    """Flatten the boats' rollouts into one dataset in collection order."""
    parts, traj_meta = [], []
    for i, (layout, entry) in enumerate(zip(layouts, meta, strict=True)):
        part = rollout.trajectory(i)
        part["confidence"] = np.full(len(part["obs"]), entry["skill"], np.float32)
        parts.append(part)
        final = rollout.finals[i]
        traj_meta.append(
            {
                **entry,
                "outcome": _outcome(final),
                **{key: final[key] for key in FINAL_KEYS},
                "final_pose": rollout.poses[rollout.lengths[i], i].tolist(),
                "layout": layout.to_dict(),
            }
        )
    return Dataset(
        env_id=USV_ENV_ID,
        episode_starts=np.concatenate([[0], np.cumsum(rollout.lengths)[:-1]]),
        traj_meta=tuple(traj_meta),
        **_concatenate(parts),
    )


def _concatenate(parts: list[dict[str, np.ndarray]]) -> dict[str, Any]:
    return {key: np.concatenate([part[key] for part in parts]) for key in parts[0]}
