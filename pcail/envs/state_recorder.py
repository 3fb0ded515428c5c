"""Per-step simulator state for replay.

:class:`StateRecorder` puts the state after each step into ``info["state"]``:
``{"qpos": ..., "qvel": ...}`` for MuJoCo tasks (Pendulum: the angle and
its rate), or the env's own
``info["pose"]`` (x, y, heading) for the USV, and the state after ``reset``
into the reset info. :func:`env_state` reads it from any supported env.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


def env_state(
    env: gym.Env, info: dict[str, Any] | None = None
) -> dict[str, np.ndarray]:
    """The replayable state of an env (unwrapped MuJoCo data, or USV pose)."""
    base = env.unwrapped
    data = getattr(base, "data", None)
    if data is not None and hasattr(data, "qpos"):
        return {
            "qpos": np.array(data.qpos, dtype=np.float64),
            "qvel": np.array(data.qvel, dtype=np.float64),
        }
    if info is not None and "pose" in info:
        return {"pose": np.asarray(info["pose"], dtype=np.float64)}
    state = getattr(base, "state", None)
    if state is not None and np.size(state) == 2:  # Pendulum: (theta, thdot)
        theta, theta_dot = np.asarray(state, dtype=np.float64).ravel()
        return {"qpos": np.array([theta]), "qvel": np.array([theta_dot])}
    return {}


class StateRecorder(gym.Wrapper):
    """Adds ``info["state"]``, the replayable simulator state, to every step."""

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        info["state"] = env_state(self.env, info)
        return obs, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, rew, terminated, truncated, info = self.env.step(action)
        info["state"] = env_state(self.env, info)
        return obs, float(rew), terminated, truncated, info
