"""Episodes recorded as the trainer records them, with the simulator's own view.

:func:`record` steps ``make_env(env_id, record=True)`` with random actions and
returns the recording (the trainer's format: reset state plus one state per
step) together with *truth*: per frame, what the simulator itself says about
the scene, from the env's own model and data rather than the replay's:

- MuJoCo: body name -> (xpos, xquat) after ``mj_forward`` on a fresh
  ``MjData`` of the env's model at that step's ``qpos``/``qvel``;
- Pendulum: ``(cos theta, sin theta)`` from the observation;
- USV: the ``pose`` the env reports in ``info``.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from mjviser.conversions import get_body_name

from pcail.envs.factory import make_env

NO_EARLY_END = {"Hopper-v5", "Walker2d-v5", "Ant-v5"}
"""Tasks whose unhealthy states end episodes; kept running for long recordings."""


def _truth(env: Any, obs: np.ndarray, info: dict[str, Any]) -> Any:
    base = env.unwrapped
    if "pose" in info:
        return np.asarray(info["pose"], dtype=np.float64).copy()
    if not hasattr(base, "data"):
        return np.asarray(obs[:2], dtype=np.float64)
    data = mujoco.MjData(base.model)
    data.qpos[:], data.qvel[:] = base.data.qpos, base.data.qvel
    mujoco.mj_forward(base.model, data)
    return {
        get_body_name(base.model, b): (data.xpos[b].copy(), data.xquat[b].copy())
        for b in range(1, base.model.nbody)
    }


def record(
    env_id: str, steps: int, seed: int = 0, *, keep_going: bool = False
) -> tuple[dict[str, Any], list[Any]]:
    """Record up to ``steps`` random steps (see module docstring).

    Args:
        env_id: The task.
        steps: Most steps to take.
        seed: Reset and action seed.
        keep_going: Do not end the episode when the body falls.
    """
    kwargs = (
        {"terminate_when_unhealthy": False}
        if keep_going and env_id in NO_EARLY_END
        else {}
    )
    env = make_env(env_id, record=True, **kwargs)
    env.action_space.seed(seed)
    try:
        obs, info = env.reset(seed=seed)
        reset_info = {k: v for k, v in info.items() if k != "state"}
        states, truth, acts, rews = [info["state"]], [_truth(env, obs, info)], [], []
        for _ in range(steps):
            act = env.action_space.sample()
            obs, rew, terminated, truncated, info = env.step(act)
            states.append(info["state"])
            truth.append(_truth(env, obs, info))
            acts.append(act)
            rews.append(rew)
            if terminated or truncated:
                break
    finally:
        env.close()
    recording = {
        "env_id": env_id,
        "seed": seed,
        "return": float(np.sum(rews)),
        "length": len(rews),
        "iteration": 3,
        "states": {k: np.stack([s[k] for s in states]) for k in states[0]},
        "acts": np.asarray(acts, dtype=np.float32),
        "rews": np.asarray(rews, dtype=np.float32),
        "reset_info": reset_info,
    }
    return recording, truth
