"""A user's own gymnasium task: a point mass pushed to the origin.

Importing this module registers ``PointMass-v0``, so a run can name it
``point_mass:PointMass-v0`` (gymnasium imports ``point_mass`` first) from any
process that has this folder on its path. The class docstring is the manual.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


class PointMass(gym.Env):
    """A unit mass on a line, pushed by a bounded force towards ``x = 0``.

    Observation ``(x, v)``; action a force in ``[-1, 1]``; with ``dt = 0.1``:
    ``v <- v + dt a``, ``x <- x + dt v``. Reward ``-(x^2 + 0.1 a^2)`` per step.
    An episode starts at ``x ~ U(-1, 1)``, ``v = 0``, terminates when the mass
    leaves ``|x| <= 2`` and is truncated after 100 steps (the registration's
    limit).
    """

    can_terminate = True
    """Episodes can end before the time limit (shown on the launch form and
    the run page; pcail.tasks.describe_task reads it)."""

    def __init__(self, dt: float = 0.1) -> None:
        self.dt = dt
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (2,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.state = np.zeros(2)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.state = np.array([self.np_random.uniform(-1.0, 1.0), 0.0])
        return self.state.astype(np.float32), {}

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        force = float(np.clip(np.asarray(action).ravel()[0], -1.0, 1.0))
        x, v = self.state
        v = v + self.dt * force
        x = x + self.dt * v
        self.state = np.array([x, v])
        reward = -(x**2 + 0.1 * force**2)
        return self.state.astype(np.float32), float(reward), abs(x) > 2.0, False, {}


def expert_action(obs: np.ndarray) -> np.ndarray:
    """A PD controller that brings the mass to rest at the origin."""
    x, v = obs
    return np.clip(np.array([-2.0 * x - 2.5 * v], dtype=np.float32), -1.0, 1.0)


if "PointMass-v0" not in gym.registry:
    gym.register(id="PointMass-v0", entry_point=PointMass, max_episode_steps=100)
